// undulate._core: the thin compiled layer under the Python package `undulate` (python/undulate).
// It converts between numpy and the C++ types and releases the GIL around computations; the
// package owns the public names, docstrings and result classes (docs/python.md).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"
#include "undulate/io/config.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/report.hpp"
#include "undulate/kinematics/trial.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics/gait.hpp"
#include "undulate/mechanics/model.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/presets.hpp"
#include "undulate/mechanics_io/report.hpp"
#include "undulate/mechanics_io/sweep.hpp"

namespace py = pybind11;
using namespace undulate;

namespace {

/// Thrown out of a computation's progress callback when Python has a pending signal (Ctrl-C):
/// the Python error (KeyboardInterrupt) is already set and is raised once the GIL is back.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

/// Polls Python's signal handlers from a computation running without the GIL. check() may be
/// called from any thread; only the thread that started the computation (Python's, OpenMP's
/// master) takes the GIL, at most every 50 ms.
class SignalPoll {
 public:
  void check() {
    if (interrupted_.load(std::memory_order_relaxed)) throw Interrupted();
    if (std::this_thread::get_id() != owner_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::milliseconds(50);
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted_ = true;
      throw Interrupted();
    }
  }

 private:
  std::thread::id owner_ = std::this_thread::get_id();
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
  std::atomic<bool> interrupted_ = false;
};

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    text += (k ? ", " : "") + std::to_string(a.shape(k));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object json_to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

// ---- kinematics -------------------------------------------------------------------------------

kinematics::TrialConfig trial_config(const std::string& config_path,
                                     const std::vector<std::string>& overrides,
                                     nlohmann::json* resolved) {
  io::ConfigDocument document = kinematics::open_trial_document(config_path, overrides);
  kinematics::TrialConfig config = kinematics::read_trial_config(document);
  *resolved = document.resolved();
  return config;
}

py::dict limb_dict(const kinematics::LimbCoordination& limb) {
  py::dict d;
  d["name"] = limb.name;
  d["present"] = limb.present;
  py::array_t<bool> stance(static_cast<py::ssize_t>(limb.stance.size()));
  auto s = stance.mutable_unchecked<1>();
  for (std::size_t t = 0; t < limb.stance.size(); ++t)
    s(static_cast<py::ssize_t>(t)) = limb.stance[t];
  d["stance"] = stance;
  d["footfalls"] =
      py::array_t<int>(static_cast<py::ssize_t>(limb.footfalls.size()), limb.footfalls.data());
  d["stride_duty_factors"] = limb.stride_duty_factors;
  d["duty_factor"] = limb.duty_factor;
  d["excursion"] = limb.excursion;
  d["verdict"] = limb.verdict;
  return d;
}

py::dict report_dict(const kinematics::TrialReport& report, const nlohmann::json& resolved) {
  const kinematics::TrialAnalysis& a = report.wave;
  py::dict d;
  d["summary"] = json_to_python(kinematics::report_summary(report));
  d["parameters"] = json_to_python(resolved);
  d["frames"] = py::array_t<long>(static_cast<py::ssize_t>(a.frames.size()), a.frames.data());
  d["time"] = a.time;
  py::array_t<bool> usable(static_cast<py::ssize_t>(a.usable.size()));
  auto u = usable.mutable_unchecked<1>();
  for (std::size_t t = 0; t < a.usable.size(); ++t) u(static_cast<py::ssize_t>(t)) = a.usable[t];
  d["usable"] = usable;
  d["shape"] = Eigen::MatrixX2d(a.shape.transpose());
  d["shape_ellipse"] = Eigen::MatrixX2d(a.loop.ellipse_trajectory.transpose());
  d["s"] = a.s_grid;
  d["curvature"] = a.curvature;
  d["curvature_projection"] = a.curvature_projection;
  d["curvature_ellipse"] = a.curvature_ellipse;
  d["centre_of_mass"] = Eigen::MatrixX2d(a.centre_of_mass.transpose());
  d["midline_points"] = a.midline_points;
  d["warnings"] = a.warnings;
  if (report.coordination) {
    const kinematics::Coordination& c = *report.coordination;
    py::dict coordination;
    coordination["fore_girdle_phase"] = c.fore_girdle_phase;
    coordination["hind_girdle_phase"] = c.hind_girdle_phase;
    coordination["w1_phase"] = c.w1_phase;
    coordination["w2_phase"] = c.w2_phase;
    py::list limbs;
    for (const auto& limb : c.limbs) limbs.append(limb_dict(limb));
    coordination["limbs"] = limbs;
    py::list strides;
    for (const auto& s : c.strides) {
      py::dict row;
      row["start_frame"] = s.start_frame;
      row["end_frame"] = s.end_frame;
      row["duration_s"] = s.duration_s;
      row["length_bl"] = s.length_bl;
      row["duty_FL"] = s.duty_factors[0];
      row["duty_FR"] = s.duty_factors[1];
      row["duty_HL"] = s.duty_factors[2];
      row["duty_HR"] = s.duty_factors[3];
      row["limb_phase_left"] = s.limb_phase_left;
      row["limb_phase_right"] = s.limb_phase_right;
      row["sigma"] = s.sigma;
      row["amplitude"] = s.amplitude;
      row["sequence"] = s.sequence;
      strides.append(row);
    }
    coordination["strides"] = strides;
    d["coordination"] = coordination;
  } else {
    d["coordination"] = py::none();
  }
  return d;
}

py::dict tracks_dict(const io::TrackSet& t) {
  py::dict d;
  d["source"] = t.source;
  d["format"] = t.format;
  d["point_names"] = t.point_names;
  d["frames"] = py::array_t<long>(static_cast<py::ssize_t>(t.frames.size()), t.frames.data());
  d["x"] = t.x;
  d["y"] = t.y;
  d["likelihood"] = t.likelihood;
  return d;
}

io::TrackSet tracks_from_arrays(const py::array& points_in, const py::object& likelihood_in,
                                std::vector<std::string> names, const py::object& frames_in,
                                const std::string& source) {
  const Array points = Array::ensure(points_in);
  if (!points || points.ndim() != 3 || points.shape(2) != 2) {
    throw std::invalid_argument("points: expected an array of shape (frames, points, 2), got " +
                                (points ? "shape " + shape_text(points) : std::string("no array")));
  }
  const auto frames = static_cast<Eigen::Index>(points.shape(0));
  const auto count = static_cast<Eigen::Index>(points.shape(1));
  io::TrackSet t;
  t.source = source;
  t.format = "arrays";
  t.x.resize(frames, count);
  t.y.resize(frames, count);
  auto p = points.unchecked<3>();
  for (Eigen::Index f = 0; f < frames; ++f) {
    for (Eigen::Index k = 0; k < count; ++k) {
      t.x(f, k) = p(f, k, 0);
      t.y(f, k) = p(f, k, 1);
    }
  }
  t.likelihood = Eigen::MatrixXd::Ones(frames, count);
  if (!likelihood_in.is_none()) {
    const Array l = Array::ensure(likelihood_in);
    if (!l || l.ndim() != 2 || l.shape(0) != frames || l.shape(1) != count) {
      throw std::invalid_argument("likelihood: expected an array of shape (" +
                                  std::to_string(frames) + ", " + std::to_string(count) +
                                  ") (frames, points), got " +
                                  (l ? "shape " + shape_text(l) : std::string("no array")));
    }
    auto lv = l.unchecked<2>();
    for (Eigen::Index f = 0; f < frames; ++f) {
      for (Eigen::Index k = 0; k < count; ++k) t.likelihood(f, k) = lv(f, k);
    }
  }
  if (names.empty()) {
    for (Eigen::Index k = 0; k < count; ++k) names.push_back("p" + std::to_string(k));
  }
  if (static_cast<Eigen::Index>(names.size()) != count) {
    throw std::invalid_argument("point_names: expected " + std::to_string(count) +
                                " names (one per point), got " + std::to_string(names.size()));
  }
  t.point_names = std::move(names);
  if (frames_in.is_none()) {
    for (Eigen::Index f = 0; f < frames; ++f) t.frames.push_back(static_cast<long>(f));
  } else {
    t.frames = frames_in.cast<std::vector<long>>();
    if (static_cast<Eigen::Index>(t.frames.size()) != frames) {
      throw std::invalid_argument("frames: expected " + std::to_string(frames) +
                                  " frame numbers, got " + std::to_string(t.frames.size()));
    }
  }
  return t;
}

/// run_trial on a tracks file or a TrackSet, without the GIL, as a dict for the package.
template <class Input>
py::dict analyze(const Input& input, const std::string& config_path,
                 const std::vector<std::string>& overrides) {
  nlohmann::json resolved;
  const kinematics::TrialConfig config = trial_config(config_path, overrides, &resolved);
  kinematics::TrialReport report;
  {
    py::gil_scoped_release release;
    report = kinematics::run_trial(input, config);
  }
  return report_dict(report, resolved);
}

// ---- mechanics --------------------------------------------------------------------------------

py::tuple loaded(mechanics::Model model, const nlohmann::json& resolved) {
  return py::make_tuple(std::move(model), json_to_python(resolved));
}

py::dict field_dict(const mechanics::Model& model, const mechanics::Field& field) {
  const auto& g = field.grid;
  const py::ssize_t n1 = g.points1;
  const py::ssize_t n2 = g.points2;
  const py::ssize_t legs = static_cast<py::ssize_t>(model.limbs.legs.size());
  py::array_t<double> r1(n1), r2(n2);
  for (py::ssize_t i = 0; i < n1; ++i) r1.mutable_at(i) = g.shape(static_cast<int>(i)).x();
  for (py::ssize_t j = 0; j < n2; ++j) r2.mutable_at(j) = g.shape(static_cast<int>(j * n1)).y();
  py::array_t<double> connection({n1, n2, py::ssize_t{3}, py::ssize_t{2}});
  py::array_t<double> height({n1, n2, py::ssize_t{3}});
  py::array_t<double> exterior({n1, n2, py::ssize_t{3}});
  py::array_t<double> bracket({n1, n2, py::ssize_t{3}});
  py::array_t<double> linearity({n1, n2});
  py::array_t<double> contact({n1, n2, legs});
  py::array_t<bool> tipover({n1, n2});
  py::array_t<bool> collision({n1, n2});
  auto A = connection.mutable_unchecked<4>();
  auto H = height.mutable_unchecked<3>();
  auto D = exterior.mutable_unchecked<3>();
  auto B = bracket.mutable_unchecked<3>();
  auto L = linearity.mutable_unchecked<2>();
  auto C = contact.mutable_unchecked<3>();
  auto T = tipover.mutable_unchecked<2>();
  auto X = collision.mutable_unchecked<2>();
  for (py::ssize_t j = 0; j < n2; ++j) {
    for (py::ssize_t i = 0; i < n1; ++i) {
      const auto& p = field.points[static_cast<std::size_t>(j * n1 + i)];
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 2; ++col) A(i, j, row, col) = p.connection(row, col);
        H(i, j, row) = p.height.total(row);
        D(i, j, row) = p.height.exterior_derivative(row);
        B(i, j, row) = p.height.bracket(row);
      }
      L(i, j) = p.linearity_error;
      for (py::ssize_t k = 0; k < legs; ++k) {
        C(i, j, k) = k < p.contact.size() ? p.contact(k) : 0.0;
      }
      T(i, j) = p.tipover;
      X(i, j) = p.collision;
    }
  }
  py::dict d;
  d["r1"] = r1;
  d["r2"] = r2;
  d["connection"] = connection;
  d["height"] = height;
  d["exterior_derivative"] = exterior;
  d["bracket"] = bracket;
  d["linearity_error"] = linearity;
  d["contact"] = contact;
  d["tipover"] = tipover;
  d["collision"] = collision;
  d["summary"] = json_to_python(mechanics_io::field_summary(model, field));
  return d;
}

/// A Python Model's document opened afresh (its text, else its preset or file) with its overrides.
io::ConfigDocument model_document(const std::string& source, const std::optional<std::string>& text,
                                  bool preset, const std::vector<std::string>& overrides) {
  io::ConfigDocument document = text     ? io::ConfigDocument::parse(*text, source)
                                : preset ? mechanics_io::preset_document(source)
                                         : mechanics_io::open_model_document(source);
  for (const auto& assignment : overrides) document.set(assignment);
  return document;
}

mechanics::GaitOptions gait_options(int steps, bool estimate_error, int stokes_radial,
                                    int stokes_angular) {
  if (steps < 2 || steps % 2 != 0) {
    throw std::invalid_argument("steps: expected an even number >= 2, got " +
                                std::to_string(steps));
  }
  if (stokes_radial < 1 || stokes_angular < 3) {
    throw std::invalid_argument("stokes quadrature: expected radial >= 1 and angular >= 3");
  }
  mechanics::GaitOptions options;
  options.integration.steps = steps;
  options.estimate_error = estimate_error;
  options.stokes_radial = stokes_radial;
  options.stokes_angular = stokes_angular;
  return options;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "undulate's compiled core; use the `undulate` package instead.";
  m.attr("__version__") = undulate::kVersion;
  m.attr("data_dir") = undulate::kDataDir;
  m.attr("scripts_dir") = undulate::kScriptsDir;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted&) {
      if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ComputationError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  // ---- kinematics
  m.def(
      "read_tracks",
      [](const std::string& path, const std::string& individual, const std::string& plane,
         const std::map<std::string, std::string>& columns) {
        io::TrackReadOptions options;
        options.individual = individual;
        options.plane = plane;
        for (const auto& [key, name] : columns) {
          if (key == "frame") {
            options.columns.frame = name;
          } else if (key == "point") {
            options.columns.point = name;
          } else if (key == "x") {
            options.columns.x = name;
          } else if (key == "y") {
            options.columns.y = name;
          } else if (key == "likelihood") {
            options.columns.likelihood = name;
          } else {
            throw std::invalid_argument("columns: unknown key '" + key +
                                        "' (expected frame, point, x, y or likelihood)");
          }
        }
        io::TrackSet tracks;
        {
          py::gil_scoped_release release;
          tracks = io::read_tracks(path, options);
        }
        return tracks_dict(tracks);
      },
      py::arg("path"), py::arg("individual") = "", py::arg("plane") = "xy",
      py::arg("columns") = std::map<std::string, std::string>{});

  m.def(
      "analyze_file",
      [](const std::string& path, const std::string& config_path,
         const std::vector<std::string>& overrides) {
        return analyze(path, config_path, overrides);
      },
      py::arg("path"), py::arg("config") = "", py::arg("overrides") = std::vector<std::string>{});

  m.def(
      "analyze_arrays",
      [](const py::array& points, const py::object& likelihood,
         const std::vector<std::string>& names, const py::object& frames, const std::string& source,
         const std::string& config_path, const std::vector<std::string>& overrides) {
        const io::TrackSet tracks = tracks_from_arrays(points, likelihood, names, frames, source);
        return analyze(tracks, config_path, overrides);
      },
      py::arg("points"), py::arg("likelihood") = py::none(),
      py::arg("point_names") = std::vector<std::string>{}, py::arg("frames") = py::none(),
      py::arg("source") = "arrays", py::arg("config") = "",
      py::arg("overrides") = std::vector<std::string>{});

  // ---- models
  py::class_<mechanics::Model>(m, "Model")
      .def_property_readonly("name", [](const mechanics::Model& model) { return model.name; })
      .def_property_readonly("shape_dim",
                             [](const mechanics::Model& model) { return model.body.shape_dim(); })
      .def_property_readonly("shape_unit",
                             [](const mechanics::Model& model) { return model.shape_unit; })
      .def_property_readonly("is_linear", &mechanics::Model::is_linear)
      .def_property_readonly("legs",
                             [](const mechanics::Model& model) {
                               std::vector<std::string> names;
                               for (const auto& leg : model.limbs.legs) names.push_back(leg.name);
                               return names;
                             })
      .def_property_readonly("field_window", [](const mechanics::Model& model) {
        return py::make_tuple(model.field.r1, model.field.r2, model.field.points);
      });

  m.def("presets", [] {
    std::vector<py::tuple> out;
    for (const auto& p : mechanics_io::model_presets()) {
      out.push_back(py::make_tuple(p.name, p.description, p.toml));
    }
    return out;
  });
  m.def(
      "preset_model",
      [](const std::string& name, const std::vector<std::string>& overrides) {
        nlohmann::json resolved;
        mechanics::Model model = mechanics_io::preset_model(name, overrides, &resolved);
        return loaded(std::move(model), resolved);
      },
      py::arg("name"), py::arg("overrides") = std::vector<std::string>{});
  m.def(
      "load_model",
      [](const std::string& name_or_path, const std::vector<std::string>& overrides) {
        nlohmann::json resolved;
        mechanics::Model model = mechanics_io::load_model(name_or_path, overrides, &resolved);
        return loaded(std::move(model), resolved);
      },
      py::arg("name_or_path"), py::arg("overrides") = std::vector<std::string>{});
  m.def(
      "model_from_toml",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& overrides) {
        io::ConfigDocument document = io::ConfigDocument::parse(text, source);
        for (const auto& assignment : overrides) document.set(assignment);
        mechanics::Model model = mechanics_io::read_model(document);
        return loaded(std::move(model), document.resolved());
      },
      py::arg("text"), py::arg("source") = "TOML text",
      py::arg("overrides") = std::vector<std::string>{});

  m.def(
      "connection",
      [](const mechanics::Model& model, const Eigen::VectorXd& r) {
        py::gil_scoped_release release;
        mechanics::MechanicsWorkspace workspace;
        return Eigen::MatrixXd(mechanics::local_connection(model, r, workspace));
      },
      py::arg("model"), py::arg("r"));
  m.def(
      "body_velocity",
      [](const mechanics::Model& model, const Eigen::VectorXd& r, const Eigen::VectorXd& r_dot) {
        if (r_dot.size() != r.size()) {
          throw std::invalid_argument("r_dot: expected " + std::to_string(r.size()) +
                                      " coordinates (as r), got " + std::to_string(r_dot.size()));
        }
        py::gil_scoped_release release;
        mechanics::MechanicsWorkspace workspace;
        return Eigen::Vector3d(mechanics::body_velocity(model, r, r_dot, workspace).vector());
      },
      py::arg("model"), py::arg("r"), py::arg("r_dot"));
  m.def(
      "height_function",
      [](const mechanics::Model& model, const Eigen::VectorXd& r, double derivative_step) {
        if (!(derivative_step > 0.0)) {
          throw std::invalid_argument("derivative_step: expected > 0");
        }
        mechanics::HeightFunction h;
        Eigen::MatrixXd a;
        {
          py::gil_scoped_release release;
          mechanics::MechanicsWorkspace workspace;
          a = mechanics::local_connection(model, r, workspace);
          mechanics::ConnectionOptions options;
          options.derivative_step = derivative_step;
          const Eigen::Vector2d r2 = r.size() == 2 ? Eigen::Vector2d(r) : Eigen::Vector2d::Zero();
          h = mechanics::height_function(model, r2, a, options, workspace);
        }
        py::dict d;
        d["total"] = h.total;
        d["exterior_derivative"] = h.exterior_derivative;
        d["bracket"] = h.bracket;
        d["connection"] = a;
        return d;
      },
      py::arg("model"), py::arg("r"), py::arg("derivative_step") = 1e-4);

  m.def(
      "compute_field",
      [](const mechanics::Model& model, std::array<double, 2> r1, std::array<double, 2> r2,
         int points1, int points2, int linearity_directions) {
        mechanics::FieldGrid grid{r1, r2, points1, points2};
        mechanics::ConnectionOptions options;
        options.linearity_directions = linearity_directions;
        mechanics::Field field;
        {
          py::gil_scoped_release release;
          SignalPoll poll;
          field = mechanics::compute_field(model, grid, options, [&poll] { poll.check(); });
        }
        return field_dict(model, field);
      },
      py::arg("model"), py::arg("r1"), py::arg("r2"), py::arg("points1"), py::arg("points2"),
      py::arg("linearity_directions") = 4);
  // field.json's "discretisation", as the CLI's field command computes it (run_field).
  m.def(
      "field_discretisation",
      [](const mechanics::Model& model, const std::string& source,
         const std::optional<std::string>& text, bool preset,
         const std::vector<std::string>& overrides, std::array<double, 2> r1,
         std::array<double, 2> r2, int points1, int points2) {
        const mechanics::FieldGrid grid{r1, r2, points1, points2};
        std::optional<mechanics::DiscretisationError> error;
        if (!model.body.modes().empty()) {  // a link chain has nothing to refine (refined_model)
          const std::optional<mechanics::Model> refined =
              mechanics_io::refined_model(model_document(source, text, preset, overrides), model);
          py::gil_scoped_release release;
          error = mechanics::discretisation_error(model, refined.value(), grid);
        }
        return json_to_python(mechanics_io::discretisation_summary(error));
      },
      py::arg("model"), py::arg("source"), py::arg("text"), py::arg("preset"), py::arg("overrides"),
      py::arg("r1"), py::arg("r2"), py::arg("points1"), py::arg("points2"));

  // ---- gaits
  py::class_<mechanics::FourierGait>(m, "Gait")
      .def(py::init<Eigen::VectorXd, Eigen::MatrixXd, Eigen::MatrixXd, std::string>(),
           py::arg("offset"), py::arg("cosine"), py::arg("sine"), py::arg("description"))
      .def_property_readonly("offset", &mechanics::FourierGait::offset)
      .def_property_readonly("description", &mechanics::FourierGait::description)
      .def_property_readonly("harmonics", &mechanics::FourierGait::harmonics)
      .def_property_readonly("shape_dim", &mechanics::FourierGait::shape_dim)
      .def("shape", &mechanics::FourierGait::shape, py::arg("phi"))
      .def("velocity", &mechanics::FourierGait::velocity, py::arg("phi"))
      .def("reversed", &mechanics::FourierGait::reversed)
      .def("signed_area", &mechanics::FourierGait::signed_area);
  m.def("parse_gait", &mechanics_io::parse_gait, py::arg("spec"));
  m.def(
      "ellipse_gait",
      [](const Eigen::Vector2d& centre, double amplitude, double flatness, double angle_deg,
         bool clockwise) {
        if (!(amplitude > 0.0) || !(flatness >= 0.0 && flatness <= 1.0)) {
          throw std::invalid_argument("ellipse: expected a > 0 and sigma in [0, 1]");
        }
        return mechanics::ellipse_gait(centre, amplitude, flatness, angle_deg, clockwise);
      },
      py::arg("centre"), py::arg("a"), py::arg("sigma"), py::arg("angle"), py::arg("clockwise"));
  m.def(
      "fit_loop",
      [](const Eigen::MatrixXd& samples, int harmonics) {
        if (harmonics < 1) throw std::invalid_argument("harmonics: expected >= 1");
        return mechanics::fit_measured_loop(samples, harmonics, "measured loop");
      },
      py::arg("samples"), py::arg("harmonics"));

  m.def(
      "gait_displacement",
      [](const mechanics::Model& model, const mechanics::FourierGait& gait, int steps,
         bool estimate_error, int stokes_radial, int stokes_angular) {
        mechanics::GaitOptions options =
            gait_options(steps, estimate_error, stokes_radial, stokes_angular);
        if (gait.shape_dim() != model.body.shape_dim()) {
          throw std::invalid_argument("gait: the loop has " + std::to_string(gait.shape_dim()) +
                                      " shape coordinates, the model " +
                                      std::to_string(model.body.shape_dim()));
        }
        mechanics::GaitDisplacement result;
        {
          py::gil_scoped_release release;
          SignalPoll poll;
          options.on_work = [&poll] { poll.check(); };
          mechanics::MechanicsWorkspace workspace;
          result = mechanics::gait_displacement(model, gait, options, workspace);
          options.on_work = nullptr;
        }
        return json_to_python(mechanics_io::gait_summary(model, gait, options, result));
      },
      py::arg("model"), py::arg("gait"), py::arg("steps") = 1000, py::arg("estimate_error") = true,
      py::arg("stokes_radial") = 12, py::arg("stokes_angular") = 96);
  m.def(
      "loop_samples",
      [](const mechanics::Model& model, const mechanics::FourierGait& gait, int samples) {
        if (samples < 2) throw std::invalid_argument("samples: expected >= 2");
        if (gait.shape_dim() != model.body.shape_dim()) {
          throw std::invalid_argument("gait: the loop has " + std::to_string(gait.shape_dim()) +
                                      " shape coordinates, the model " +
                                      std::to_string(model.body.shape_dim()));
        }
        std::vector<std::string> names;
        for (const auto& c : mechanics_io::loop_columns(model)) names.push_back(c.name);
        const auto rows = mechanics_io::loop_rows(model, gait, samples);
        Eigen::MatrixXd table(static_cast<Eigen::Index>(rows.size()),
                              static_cast<Eigen::Index>(names.size()));
        for (std::size_t i = 0; i < rows.size(); ++i) {
          for (std::size_t k = 0; k < rows[i].size() && k < names.size(); ++k) {
            table(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
          }
        }
        return py::make_tuple(names, table);
      },
      py::arg("model"), py::arg("gait"), py::arg("samples") = 200);

  // ---- sweeps
  m.def(
      "run_sweep",
      [](const mechanics::Model& model, const std::string& source,
         const std::optional<std::string>& text, const std::vector<std::string>& overrides,
         const mechanics::FourierGait& gait, const std::optional<std::string>& spec,
         const std::vector<std::pair<std::string, std::vector<double>>>& axes, int steps,
         const std::string& journal) {
        std::vector<mechanics_io::SweepAxis> list;
        bool model_keys = false;
        std::string gait_field;
        for (const auto& [key, values] : axes) {
          if (values.empty()) throw std::invalid_argument("vary " + key + ": no values");
          const auto target = mechanics_io::sweep_target(key);
          model_keys = model_keys || target == mechanics_io::SweepTarget::model_key;
          if (target == mechanics_io::SweepTarget::gait_field && gait_field.empty()) {
            gait_field = key;
          }
          list.push_back({key, values, target});
        }
        if (!gait_field.empty() && !spec) {
          throw std::invalid_argument("vary " + gait_field +
                                      ": a gait field can only be varied on a gait SPEC");
        }
        // A built model serves as is; model keys need its document, read afresh per point.
        mechanics_io::SweepModel sweep_model =
            model_keys ? mechanics_io::SweepModel([source, text, overrides] {
              io::ConfigDocument document = text ? io::ConfigDocument::parse(*text, source)
                                                 : mechanics_io::open_model_document(source);
              for (const auto& assignment : overrides) document.set(assignment);
              return document;
            })
                       : mechanics_io::SweepModel(model);
        mechanics_io::SweepGait sweep_gait =
            gait_field.empty() ? mechanics_io::SweepGait(gait) : mechanics_io::SweepGait(*spec);
        const mechanics_io::Sweep sweep{std::move(sweep_model), std::move(sweep_gait), list,
                                        gait_options(steps, false, 12, 96)};
        nlohmann::json fingerprint = {{"model", source},
                                      {"text", text.value_or("")},
                                      {"overrides", overrides},
                                      {"gait", spec.value_or(gait.description())},
                                      {"steps", steps}};
        for (const auto& axis : sweep.axes) fingerprint["axes"][axis.key] = axis.values;
        mechanics_io::SweepResult result;
        {
          py::gil_scoped_release release;
          SignalPoll poll;
          result = mechanics_io::run_sweep(sweep, fingerprint.dump(), journal,
                                           [&poll] { poll.check(); });
        }
        std::vector<std::string> columns;
        for (const auto& c : result.columns) columns.push_back(c.name);
        std::vector<std::vector<std::string>> cells;
        for (auto& row : result.rows) cells.push_back(std::move(row.cells));
        return py::make_tuple(columns, cells);
      },
      py::arg("model"), py::arg("source"), py::arg("text"), py::arg("overrides"), py::arg("gait"),
      py::arg("spec"), py::arg("axes"), py::arg("steps") = 400, py::arg("journal") = "");
}
