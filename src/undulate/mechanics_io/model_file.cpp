#include "undulate/mechanics_io/model_file.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/optimal_frame.hpp"
#include "undulate/mechanics_io/presets.hpp"

namespace undulate::mechanics_io {
namespace {

using io::Bounds;
using io::ConfigTable;
using namespace mechanics;

// `frame_points` > 0 when the frame is the minimum-perturbation one (its grid's points per axis);
// the frame returned is then its com-mean base.
BodyFrame read_frame(const ConfigTable& body, bool chain, const Eigen::VectorXd& link_lengths,
                     int& frame_points) {
  const int links = static_cast<int>(link_lengths.size());
  const std::string fallback = chain && links % 2 == 1 ? "link-centre" : "com-mean";
  const std::string kind = body.string(
      "frame", fallback,
      chain ? std::vector<std::string>{"com-mean", "material-point", "link-centre",
                                       "minimum-perturbation"}
            : std::vector<std::string>{"com-mean", "material-point", "minimum-perturbation"});
  // Both are read whatever the frame, so switching frames by an override needs no other edit.
  const double s = body.number("frame_s", 0.5, Bounds::closed(0.0, 1.0));
  const int link = chain ? body.integer("frame_link", (links + 1) / 2, 1, links) : 0;
  BodyFrame frame;
  frame_points = 0;
  if (kind == "minimum-perturbation") {
    frame_points = body.integer("frame_points", 33, 3, 401);
    return frame;
  }
  if (kind == "com-mean") return frame;
  frame.kind = BodyFrame::Kind::material_point;
  if (kind == "material-point") {
    frame.s = s;
    return frame;
  }
  double start = 0.0;
  for (int k = 0; k < link - 1; ++k) start += link_lengths(k);
  frame.s = start + 0.5 * link_lengths(link - 1);
  return frame;
}

// `max_elements`: kMaxElements, or twice that for the convergence diagnostic's refined model.
Body read_backbone(const ConfigTable& body, std::string& unit, int& frame_points,
                   int max_elements) {
  unit = "1/BL";
  // Converged studies need 64 to 256 elements (docs/mechanics.md).
  const int elements = body.integer("elements", 64, 2, max_elements);
  const int points = body.integer("points_per_element", 1, 1, 16);
  std::vector<CurvatureMode> modes;
  if (body.has("modes") && body.has("spatial_frequency")) {
    // Blame the one that an override added: the other came with the model (a preset's
    // spatial_frequency, say), and finish() would otherwise call it an unknown key.
    const bool modes_given = body.overridden("modes");
    const char* given = modes_given ? "modes" : "spatial_frequency";
    const char* other = modes_given ? "spatial_frequency" : "modes";
    const std::string basis =
        "a backbone's curvature basis is body.modes or body.spatial_frequency, not both";
    if (modes_given != body.overridden("spatial_frequency")) {
      const std::string where = body.where(other);
      const std::string source = where.substr(0, where.size() - body.key_path(other).size() - 2);
      body.fail(given, "conflicts with the model's " + body.key_path(other) + " (" + source +
                           "): " + basis +
                           "; for the other basis edit a copy of the model (`undulate presets "
                           "show NAME` prints a preset)");
    }
    body.fail("modes", "conflicts with body.spatial_frequency: " + basis);
  }
  if (body.has("modes")) {
    for (const auto& mode : body.tables("modes")) {
      const std::string kind = mode.string("kind", "sin", {"sin", "cos", "power"});
      if (kind == "power") {
        modes.push_back(
            {CurvatureMode::Kind::power, mode.number("power", 0.0, Bounds::non_negative())});
      } else {
        modes.push_back({kind == "sin" ? CurvatureMode::Kind::sine : CurvatureMode::Kind::cosine,
                         mode.number("frequency", 1.0, Bounds::positive())});
      }
      mode.finish();
    }
    if (modes.empty()) body.fail("modes", "the curvature basis is empty");
  } else {
    modes = serpenoid_modes(body.number("spatial_frequency", 1.0, Bounds::positive()));
  }
  const BodyFrame frame = read_frame(body, false, Eigen::VectorXd(), frame_points);
  return Body::curvature_backbone(std::move(modes), elements, frame, points);
}

Body read_chain(const ConfigTable& body, std::string& unit, int& frame_points) {
  unit = "rad";
  const int links = body.integer("links", 3, 2, 10000);
  std::vector<double> lengths = body.numbers(
      "lengths", std::vector<double>(static_cast<std::size_t>(links), 1.0), Bounds::positive());
  if (static_cast<int>(lengths.size()) != links) {
    body.fail("lengths", "has " + std::to_string(lengths.size()) + " entries for " +
                             std::to_string(links) + " links");
  }
  Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(links - 1, links - 1);
  if (body.has("joint_basis")) {
    const auto rows = body.matrix("joint_basis");
    if (static_cast<int>(rows.size()) != links - 1 || rows.front().empty()) {
      body.fail("joint_basis", "needs one row per joint (" + std::to_string(links - 1) + ")");
    }
    basis.resize(links - 1, static_cast<int>(rows.front().size()));
    for (int i = 0; i < basis.rows(); ++i) {
      for (int j = 0; j < basis.cols(); ++j) {
        basis(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      }
    }
  }
  Eigen::VectorXd normalised(links);
  double total = 0.0;
  for (double l : lengths) total += l;
  for (int k = 0; k < links; ++k) normalised(k) = lengths[static_cast<std::size_t>(k)] / total;
  const int points = body.integer("points_per_link", 2, 1, 64);
  const BodyFrame frame = read_frame(body, true, normalised, frame_points);
  return Body::link_chain(lengths, basis, frame, points);
}

// The coefficients each law reads (read_law below).
const std::array<std::pair<const char*, std::array<const char*, 3>>, 3> kLawKeys = {{
    {"viscous", {"drag_ratio", nullptr, nullptr}},
    {"coulomb", {"mu_t", "mu_f", "mu_b"}},
    {"granular", {"c_s", "c_f", "gamma0"}},
}};

// Coefficients of a law other than `law` in a law's table. When `law` itself came from an override
// (`substrate.law=coulomb`, the CLI's --set, on a granular preset), the file's coefficients of the
// old law are dropped: the new law reads its own keys, or their defaults. Otherwise (in the file,
// or overridden themselves) they are an error that says how to switch laws.
void drop_other_laws(const ConfigTable& table, const std::string& law) {
  for (const auto& [other, keys] : kLawKeys) {
    if (law == other) continue;
    for (const char* key : keys) {
      if (key == nullptr || !table.has(key)) continue;
      if (table.overridden("law") && !table.overridden(key)) {
        table.ignore(key);
        continue;
      }
      table.fail(key, std::string("is a coefficient of the ") + other + " law, not of " + law +
                          " (to switch laws, an override " + table.key_path("law") + "=" + law +
                          " drops the other law's coefficients)");
    }
  }
}

ForceLaw read_law(const ConfigTable& substrate, const std::string& law) {
  if (law == "viscous") return ViscousLaw{substrate.number("drag_ratio", 2.0, Bounds::positive())};
  if (law == "coulomb") {
    return CoulombLaw{substrate.number("mu_t", 2.0, Bounds::positive()),
                      substrate.number("mu_f", 1.0, Bounds::positive()),
                      substrate.number("mu_b", 1.5, Bounds::positive())};
  }
  return GranularLaw{substrate.number("c_s", 0.51, Bounds::non_negative()),
                     substrate.number("c_f", 0.28, Bounds::positive()),
                     substrate.number("gamma0", 4.06, Bounds::non_negative())};
}

ForceLaw read_law(const ConfigTable& substrate) {
  const std::string law = substrate.string("law", "viscous", {"viscous", "coulomb", "granular"});
  drop_other_laws(substrate, law);
  return read_law(substrate, law);
}

// A girdle: on a backbone at arc length KEY_s; on a chain on link KEY_link (1-based) at
// `girdle_position` of its length from the link's head end.
MaterialPoint read_girdle(const ConfigTable& limbs, const Body& body, bool chain,
                          const std::string& which, double default_s, double& s) {
  if (!chain) {
    s = limbs.number(which + "_s", default_s, Bounds::closed(0.0, 1.0));
    return body.material_point(s);
  }
  const int links = body.segment_count();
  const int link = limbs.integer(which + "_link", default_s == 0.0 ? 1 : links, 1, links) - 1;
  const double position = limbs.number("girdle_position", 0.5, Bounds::closed(0.0, 1.0));
  double start = 0.0;
  for (int k = 0; k < link; ++k) start += body.segment_lengths()(k);
  s = start + position * body.segment_lengths()(link);
  return body.material_point(s, link);
}

// Touchdown phases of a schedule: FL at `fore_touchdown`, the hind leg on the same side
// `limb_phase` of a cycle earlier (it leads), the right legs half a cycle after the left; each
// can be given directly.
double read_touchdown(const ConfigTable& schedule, const std::string& leg) {
  const double fore = schedule.number("fore_touchdown", 0.0, Bounds::closed(0.0, 1.0));
  const double lead = schedule.number("limb_phase", 0.25, Bounds::closed(0.0, 1.0));
  double fallback = leg[0] == 'F' ? fore : fore - lead;
  if (leg[1] == 'R') fallback += 0.5;
  fallback -= std::floor(fallback);
  return schedule.number(leg, fallback, Bounds::closed(0.0, 1.0));
}

Limbs read_limbs(const ConfigTable& limbs_table, const Body& body, bool chain,
                 const ForceLaw& substrate_law) {
  Limbs limbs;
  const std::string girdles = limbs_table.string("girdles", "both", {"both", "fore", "hind"});
  const std::string rule = limbs_table.string("contact", chain ? "half-plane" : "girdle-phase",
                                              {"girdle-phase", "half-plane", "schedule"});
  limbs.rule = rule == "girdle-phase" ? ContactRule::girdle_phase
               : rule == "half-plane" ? ContactRule::half_plane
                                      : ContactRule::schedule;
  const double default_width = limbs.rule == ContactRule::girdle_phase ? 0.5
                               : limbs.rule == ContactRule::half_plane ? 0.1
                                                                       : 0.02;
  limbs.contact_width = limbs_table.number("contact_width", default_width, Bounds::positive());
  limbs.weight_share = limbs_table.number("gamma", 0.17, Bounds::closed(0.0, 1.0));
  limbs.belly_width = limbs_table.number("belly_width", 0.1, Bounds::non_negative());
  const double length = limbs_table.number("length", 0.17, Bounds::non_negative());
  const double sign = limbs.rule == ContactRule::half_plane
                          ? limbs_table.number("half_plane_sign", 1.0, Bounds::closed(-1.0, 1.0))
                          : 1.0;
  if (sign == 0.0) limbs_table.fail("half_plane_sign", "must be +1 or -1");

  const ConfigTable schedule = limbs_table.table("schedule");
  const double duty = limbs.rule == ContactRule::schedule
                          ? schedule.number("duty_factor", 0.5, Bounds{0.0, 1.0, true, true})
                          : 0.5;

  const ConfigTable foot = limbs_table.table("foot");
  const std::string foot_law =
      foot.string("law", "isotropic", {"isotropic", "viscous", "coulomb", "granular"});
  drop_other_laws(foot, foot_law);
  limbs.foot_law = foot_law == "isotropic" ? isotropic(substrate_law) : read_law(foot, foot_law);
  foot.finish();

  for (const std::string which : {"fore", "hind"}) {
    if (girdles != "both" && girdles != which) continue;
    const auto girdle = static_cast<int>(limbs.girdles.size());
    double s = 0.0;
    limbs.girdles.push_back(
        read_girdle(limbs_table, body, chain, which, which == "fore" ? 0.0 : 1.0, s));
    for (const double side : {1.0, -1.0}) {
      Leg leg;
      leg.name = std::string(1, static_cast<char>(std::toupper(which[0]))) + (side > 0 ? "L" : "R");
      leg.girdle = girdle;
      leg.side = side;
      leg.length = length;
      if (limbs.rule == ContactRule::schedule) {
        leg.contact = PhaseSchedule{read_touchdown(schedule, leg.name), duty};
      } else if (limbs.rule == ContactRule::half_plane) {
        leg.contact = half_plane_switch(leg.name, sign);
      } else {
        try {
          leg.contact = girdle_phase_switch(body.modes(), s, side);
        } catch (const InputError& error) {
          limbs_table.fail("contact", error.what());
        }
      }
      limbs.legs.push_back(std::move(leg));
    }
  }
  schedule.finish();
  return limbs;
}

std::array<double, 2> read_range(const ConfigTable& table, std::string_view key,
                                 std::array<double, 2> fallback) {
  const auto values = table.numbers(key, {fallback[0], fallback[1]});
  if (values.size() != 2 || !(values[0] < values[1])) {
    table.fail(key, "expected [lower, upper] with lower < upper");
  }
  if (!(std::abs(values[0]) <= kMaxWindow && std::abs(values[1]) <= kMaxWindow)) {
    table.fail(key, "expected a window within [-1e6, 1e6]");
  }
  return {values[0], values[1]};
}

Model read_model(io::ConfigDocument& document, int max_elements) {
  const ConfigTable root = ConfigTable::root(document);
  const std::string name = root.string("name", document.source(), {});
  const ConfigTable body_table = root.table("body");
  const std::string kind = body_table.string("kind", "backbone", {"backbone", "chain"});
  std::string unit;
  int frame_points = 0;
  Body body = kind == "chain" ? read_chain(body_table, unit, frame_points)
                              : read_backbone(body_table, unit, frame_points, max_elements);
  const std::string quadrature =
      body_table.string("contact_quadrature", "auto", {"auto", "split-segments", "points"});
  body_table.finish();

  const ConfigTable substrate = root.table("substrate");
  ForceLaw law = read_law(substrate);
  substrate.finish();

  Limbs limbs;
  if (root.has("limbs")) {
    const ConfigTable limbs_table = root.table("limbs");
    limbs = read_limbs(limbs_table, body, kind == "chain", law);
    limbs_table.finish();
  }

  const ConfigTable solver_table = root.table("solver");
  SolverOptions solver;
  solver.tolerance = solver_table.number("tolerance", solver.tolerance, Bounds::positive());
  solver.max_iterations = solver_table.integer("max_iterations", solver.max_iterations, 1, 100000);
  solver.regulariser = solver_table.number("regulariser", solver.regulariser, Bounds::positive());
  solver_table.finish();

  const ConfigTable field_table = root.table("field");
  FieldWindow field;
  field.r1 = read_range(field_table, "r1", field.r1);
  field.r2 = read_range(field_table, "r2", field.r2);
  field.points = field_table.integer("points", field.points, 2, 2001);
  field_table.finish();
  root.finish();
  Model model{name,
              std::move(body),
              law,
              quadrature == "auto"             ? Model::TrunkQuadrature::automatic
              : quadrature == "split-segments" ? Model::TrunkQuadrature::split_segments
                                               : Model::TrunkQuadrature::points,
              std::move(limbs),
              solver,
              field,
              unit};
  if (frame_points > 0) {
    // Hatton & Choset's frame, computed on the model's field window (docs/mechanics.md).
    FieldGrid grid;
    grid.r1 = field.r1;
    grid.r2 = field.r2;
    grid.points1 = frame_points;
    grid.points2 = frame_points;
    if (model.body.shape_dim() != 2) {
      body_table.fail("frame", "the minimum-perturbation frame needs a 2-D shape space");
    }
    if (model.limbs.depends_on_phase()) {
      body_table.fail("frame",
                      "the minimum-perturbation frame needs contact that depends on the "
                      "shape, not on a schedule");
    }
    return minimum_perturbation_model(model, grid);
  }
  return model;
}

}  // namespace

Model read_model(io::ConfigDocument& document) {
  return read_model(document, kMaxElements);
}

io::ConfigDocument open_model_document(const std::string& name_or_path) {
  if (std::filesystem::is_regular_file(name_or_path)) {
    return io::ConfigDocument::from_file(name_or_path);
  }
  for (const auto& preset : model_presets()) {
    if (preset.name == name_or_path) {
      return io::ConfigDocument::parse(preset.toml, "preset " + preset.name);
    }
  }
  std::error_code error;
  if (std::filesystem::exists(name_or_path, error)) {
    throw InputError(name_or_path +
                     ": not a regular file (a folder, device or FIFO); a model is a TOML file "
                     "or a preset name");
  }
  std::string names;
  for (const auto& preset : model_presets()) names += (names.empty() ? "" : ", ") + preset.name;
  throw InputError(name_or_path + ": no such model file or preset (presets: " + names + ")");
}

io::ConfigDocument open_model_document(const std::string& name_or_path,
                                       const std::vector<std::string>& overrides) {
  io::ConfigDocument document = open_model_document(name_or_path);
  for (const auto& assignment : overrides) document.set(assignment);
  return document;
}

Model load_model(const std::string& name_or_path, const std::vector<std::string>& overrides,
                 nlohmann::json* resolved_parameters) {
  io::ConfigDocument document = open_model_document(name_or_path, overrides);
  Model model = read_model(document);
  if (resolved_parameters != nullptr) *resolved_parameters = document.resolved();
  return model;
}

std::optional<Model> load_refined_model(const std::string& name_or_path,
                                        const std::vector<std::string>& overrides,
                                        const Model& model) {
  if (model.body.modes().empty()) return std::nullopt;
  return refined_model(open_model_document(name_or_path, overrides), model);
}

std::optional<Model> refined_model(io::ConfigDocument document, const Model& model) {
  if (model.body.modes().empty()) return std::nullopt;
  document.set("body.elements=" + std::to_string(2 * model.body.segment_count()));
  return read_model(document, 2 * kMaxElements);
}

}  // namespace undulate::mechanics_io
