#include "undulate/mechanics/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <type_traits>

#include <nlopt.h>

#include "undulate/core/error.hpp"
#include "undulate/core/runtime_library.hpp"
#include "undulate/mechanics/body.hpp"
#include "undulate/mechanics/grid_interpolation.hpp"

namespace undulate::mechanics {
namespace {

// NLopt's C API, loaded when an optimisation first runs (core/runtime_library.hpp) rather than
// linked: only `undulate optimize` needs it. UNDULATE_NLOPT_LIBRARY is the soname of the
// NLopt the build found (src/undulate/mechanics/CMakeLists.txt).
struct NloptApi {
  decltype(&nlopt_create) create;
  decltype(&nlopt_destroy) destroy;
  decltype(&nlopt_optimize) optimize;
  decltype(&nlopt_force_stop) force_stop;
  decltype(&nlopt_set_lower_bounds1) set_lower_bounds1;
  decltype(&nlopt_set_upper_bounds1) set_upper_bounds1;
  decltype(&nlopt_set_max_objective) set_max_objective;
  decltype(&nlopt_add_inequality_constraint) add_inequality_constraint;
  decltype(&nlopt_set_xtol_abs1) set_xtol_abs1;
  decltype(&nlopt_set_ftol_rel) set_ftol_rel;
  decltype(&nlopt_set_maxeval) set_maxeval;
  decltype(&nlopt_set_initial_step1) set_initial_step1;
};

// The loaded API, or ComputationError when the library or one of its symbols cannot be found
// (a failed load is retried next call).
const NloptApi& nlopt() {
  static std::mutex mutex;
  static NloptApi api;
  static bool loaded = false;
  const std::lock_guard lock(mutex);
  if (loaded) return api;
  std::string error;
  const auto library = RuntimeLibrary::open(UNDULATE_NLOPT_LIBRARY, false, error);
  auto fail = [&](const std::string& what) {
    throw ComputationError(std::string("optimising needs ") + UNDULATE_NLOPT_LIBRARY +
                           " (Debian's libnlopt-cxx-dev, scripts/setup): " + what);
  };
  if (!library) fail(error);
  auto symbol = [&](auto& target, const char* name) {
    target = library->find<std::remove_reference_t<decltype(target)>>(name);
    if (target == nullptr) fail(std::string("no symbol ") + name);
  };
  symbol(api.create, "nlopt_create");
  symbol(api.destroy, "nlopt_destroy");
  symbol(api.optimize, "nlopt_optimize");
  symbol(api.force_stop, "nlopt_force_stop");
  symbol(api.set_lower_bounds1, "nlopt_set_lower_bounds1");
  symbol(api.set_upper_bounds1, "nlopt_set_upper_bounds1");
  symbol(api.set_max_objective, "nlopt_set_max_objective");
  symbol(api.add_inequality_constraint, "nlopt_add_inequality_constraint");
  symbol(api.set_xtol_abs1, "nlopt_set_xtol_abs1");
  symbol(api.set_ftol_rel, "nlopt_set_ftol_rel");
  symbol(api.set_maxeval, "nlopt_set_maxeval");
  symbol(api.set_initial_step1, "nlopt_set_initial_step1");
  loaded = true;
  return api;
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kWindowTolerance = 2e-3;

// The radical inverse of `index` in `base`: the Halton sequence's coordinate.
double halton(int index, int base) {
  double value = 0.0;
  double scale = 1.0 / base;
  for (int i = index; i > 0; i /= base, scale /= base) value += scale * (i % base);
  return value;
}

std::string describe_nlopt(nlopt_result code, int max_evaluations) {
  switch (code) {
    case NLOPT_SUCCESS:
      return "converged (NLopt success)";
    case NLOPT_STOPVAL_REACHED:
      return "converged: reached the objective's stop value";
    case NLOPT_FTOL_REACHED:
      return "converged: the objective changed by less than ftol_rel";
    case NLOPT_XTOL_REACHED:
      return "converged: the parameters changed by less than xtol";
    case NLOPT_MAXEVAL_REACHED:
      return "not converged: stopped at the evaluation limit (" + std::to_string(max_evaluations) +
             ")";
    case NLOPT_MAXTIME_REACHED:
      return "not converged: stopped at the time limit";
    case NLOPT_FAILURE:
      return "NLopt failed (generic failure)";
    case NLOPT_INVALID_ARGS:
      return "NLopt rejected its arguments (invalid bounds or options)";
    case NLOPT_OUT_OF_MEMORY:
      return "NLopt ran out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "NLopt stopped: roundoff errors limited progress";
    case NLOPT_FORCED_STOP:
      return "stopped: the objective or a constraint failed";
    default:
      return "NLopt result " + std::to_string(static_cast<int>(code));
  }
}

bool converged_code(nlopt_result code) {
  return code == NLOPT_SUCCESS || code == NLOPT_STOPVAL_REACHED || code == NLOPT_FTOL_REACHED ||
         code == NLOPT_XTOL_REACHED;
}

std::string format_vector(const Eigen::VectorXd& x) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    out += (i ? ", " : "") + format_number(x[i]);
  }
  return out + ")";
}

// The family's free parameters, their bounds and the loop they describe.
struct Family {
  GaitFamily kind = GaitFamily::ellipse;
  int harmonics = 1;
  // Ellipse: indices into kEllipseParameters; Fourier: into (cx, cy, a1_1, a1_2, b1_1, …).
  std::vector<int> free;
  Eigen::VectorXd all;  // every parameter, fixed ones at their values
  std::vector<std::string> names;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  bool needs_window_constraint = true;

  Eigen::VectorXd natural(const double* u) const {
    Eigen::VectorXd x(static_cast<Eigen::Index>(free.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = lower[i] + u[i] * (upper[i] - lower[i]);
    return x;
  }
  Eigen::VectorXd scaled(const Eigen::VectorXd& x) const {
    return ((x - lower).array() / (upper - lower).array()).matrix();
  }

  FourierGait gait(const Eigen::VectorXd& x, bool clockwise) const {
    Eigen::VectorXd p = all;
    for (std::size_t i = 0; i < free.size(); ++i) p[free[i]] = x[static_cast<Eigen::Index>(i)];
    if (kind == GaitFamily::ellipse) {
      return ellipse_from_parameters({p[0], p[1], p[2], p[3], p[4]}, clockwise);
    }
    Eigen::MatrixXd cosine(2, harmonics);
    Eigen::MatrixXd sine(2, harmonics);
    for (int k = 0; k < harmonics; ++k) {
      cosine.col(k) = p.segment<2>(2 + 4 * k);
      sine.col(k) = p.segment<2>(4 + 4 * k);
    }
    return FourierGait(p.head<2>(), cosine, sine, "fourier:" + std::to_string(harmonics));
  }
};

Family make_family(const OptimizeOptions& options) {
  Family family;
  family.kind = options.family;
  family.harmonics = options.harmonics;
  const auto& window1 = options.window_r1;
  const auto& window2 = options.window_r2;
  if (options.family == GaitFamily::ellipse) {
    const std::array<std::array<double, 2>, 5> bounds = {
        options.amplitude, std::array<double, 2>{0.0, 1.0}, std::array<double, 2>{-90.0, 90.0},
        window1, window2};
    family.all.resize(5);
    for (int i = 0; i < 5; ++i) {
      const auto& fixed = options.fixed[static_cast<std::size_t>(i)];
      family.all[i] = fixed.value_or(0.5 * (bounds[i][0] + bounds[i][1]));
      if (!fixed) family.free.push_back(i);
    }
    std::vector<double> lower;
    std::vector<double> upper;
    for (int i : family.free) {
      family.names.emplace_back(kEllipseParameters[static_cast<std::size_t>(i)]);
      lower.push_back(bounds[i][0]);
      upper.push_back(bounds[i][1]);
    }
    family.lower =
        Eigen::Map<Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
    family.upper =
        Eigen::Map<Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
    // With the centre fixed, the largest a decides whether the loop can leave the window.
    const bool centre_fixed = options.fixed[3] && options.fixed[4];
    const double a_max = options.fixed[0].value_or(options.amplitude[1]);
    family.needs_window_constraint =
        !centre_fixed || family.all[3] - a_max < window1[0] || family.all[3] + a_max > window1[1] ||
        family.all[4] - a_max < window2[0] || family.all[4] + a_max > window2[1];
    return family;
  }
  const int size = 2 + 4 * options.harmonics;
  family.all = Eigen::VectorXd::Zero(size);
  std::vector<double> lower;
  std::vector<double> upper;
  for (int i = 0; i < size; ++i) {
    if (i < 2) {
      const auto& fixed = options.fixed[static_cast<std::size_t>(3 + i)];
      const auto& window = i == 0 ? window1 : window2;
      family.all[i] = fixed.value_or(0.5 * (window[0] + window[1]));
      if (fixed) continue;
      family.names.emplace_back(i == 0 ? "cx" : "cy");
      lower.push_back(window[0]);
      upper.push_back(window[1]);
    } else {
      const int k = (i - 2) / 4 + 1;
      const int slot = (i - 2) % 4;
      family.names.push_back(std::string(slot < 2 ? "a" : "b") + std::to_string(k) + "_" +
                             std::to_string(slot % 2 + 1));
      lower.push_back(-options.amplitude[1]);
      upper.push_back(options.amplitude[1]);
    }
    family.free.push_back(i);
  }
  family.lower = Eigen::Map<Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
  family.upper = Eigen::Map<Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  family.needs_window_constraint = true;
  return family;
}

// Deterministic start `index` (Halton point) in the scaled box; Fourier loops start as ellipses
// (first harmonic only) so that every start is a simple loop.
Eigen::VectorXd start_point(const Family& family, const OptimizeOptions& options, int index,
                            bool clockwise) {
  static constexpr std::array<int, 8> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19};
  if (family.kind == GaitFamily::ellipse) {
    Eigen::VectorXd u(static_cast<Eigen::Index>(family.free.size()));
    for (Eigen::Index d = 0; d < u.size(); ++d) {
      u[d] = halton(index + 1, kPrimes[static_cast<std::size_t>(d) % kPrimes.size()]);
    }
    return u;
  }
  const double lo = options.amplitude[0];
  const double hi = options.amplitude[1];
  // Half the amplitude range keeps the start well inside the window.
  const double a = lo + halton(index + 1, 2) * (0.5 * (lo + hi) - lo);
  const double sigma = 0.2 + 0.8 * halton(index + 1, 3);
  const double angle = -90.0 + 180.0 * halton(index + 1, 5);
  const FourierGait ellipse =
      ellipse_from_parameters({a, sigma, angle, family.all[0], family.all[1]}, clockwise);
  Eigen::VectorXd x(static_cast<Eigen::Index>(family.free.size()));
  for (std::size_t i = 0; i < family.free.size(); ++i) {
    const int p = family.free[i];
    double value = 0.0;
    if (p < 2) {
      value = family.all[p];
    } else if (p < 6) {
      value = p < 4 ? ellipse.shape(0.0)[p - 2] - family.all[p - 2] : ellipse.velocity(0.0)[p - 4];
    }
    x[static_cast<Eigen::Index>(i)] = value;
  }
  return family.scaled(x);
}

// How far the loop leaves the window (≤ 0 inside), sampled at the Stokes quadrature's phases.
double window_excess(const FourierGait& gait, const OptimizeOptions& options) {
  double excess = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 96; ++i) {
    const Eigen::VectorXd r = gait.shape(kTwoPi * i / 96);
    excess = std::max({excess, options.window_r1[0] - r[0], r[0] - options.window_r1[1],
                       options.window_r2[0] - r[1], r[1] - options.window_r2[1]});
  }
  return excess;
}

// One local optimisation's state, handed to NLopt's C callbacks.
struct Context {
  const Model* model = nullptr;
  const OptimizeOptions* options = nullptr;
  const Family* family = nullptr;
  const HeightInterpolant* interpolant = nullptr;  // null: exact objective
  bool clockwise = true;
  nlopt_opt opt = nullptr;
  MechanicsWorkspace workspace;
  int evaluations = 0;
  std::string failure;
  // Every evaluated point's objective and constraint values (NLopt evaluates them at the same
  // points), so that a COBYLA end point just outside a constraint can fall back to the best
  // evaluated point inside.
  struct Record {
    double objective = std::numeric_limits<double>::quiet_NaN();
    double window = std::numeric_limits<double>::quiet_NaN();
    double tipover = std::numeric_limits<double>::quiet_NaN();
    double collision = std::numeric_limits<double>::quiet_NaN();
  };
  std::map<std::vector<double>, Record> seen;
  Record& record(const double* u) { return seen[std::vector<double>(u, u + family->free.size())]; }

  double objective(const Eigen::VectorXd& x) {
    const FourierGait gait = family->gait(x, clockwise);
    double forward =
        interpolant
            ? interpolant->stokes(gait).x()
            : exact_displacement(*model, gait, options->objective_integration, workspace).x();
    if (options->per_path_length) forward /= path_length(gait);
    return forward;
  }

  // Runs `body` for NLopt: a thrown error or a non-finite value stops the run, naming the point.
  template <class Fn>
  double guarded(const double* u, const char* what, Fn body) {
    const Eigen::VectorXd x = family->natural(u);
    try {
      const double value = body(x);
      if (std::isfinite(value)) return value;
      failure = std::string("non-finite ") + what + " at " + format_vector(x);
    } catch (const std::exception& e) {
      failure = std::string(what) + " failed at " + format_vector(x) + ": " + e.what();
    }
    nlopt().force_stop(opt);
    return 0.0;
  }
};

double objective_callback(unsigned, const double* u, double*, void* data) {
  auto& context = *static_cast<Context*>(data);
  ++context.evaluations;
  return context.record(u).objective = context.guarded(
             u, "objective", [&](const Eigen::VectorXd& x) { return context.objective(x); });
}

double window_callback(unsigned, const double* u, double*, void* data) {
  auto& context = *static_cast<Context*>(data);
  return context.record(u).window =
             context.guarded(u, "window constraint", [&](const Eigen::VectorXd& x) {
               return window_excess(context.family->gait(x, context.clockwise), *context.options);
             });
}

double tipover_callback(unsigned, const double* u, double*, void* data) {
  auto& context = *static_cast<Context*>(data);
  return context.record(u).tipover =
             context.guarded(u, "tip-over constraint", [&](const Eigen::VectorXd& x) {
               return tipover_fraction(*context.model, context.family->gait(x, context.clockwise),
                                       context.options->tipover_samples, context.workspace);
             });
}

double collision_callback(unsigned, const double* u, double*, void* data) {
  auto& context = *static_cast<Context*>(data);
  return context.record(u).collision =
             context.guarded(u, "collision constraint", [&](const Eigen::VectorXd& x) {
               return collision_fraction(*context.model, context.family->gait(x, context.clockwise),
                                         context.options->tipover_samples, context.workspace);
             });
}

struct Tolerances {
  double xtol;
  double ftol_rel;
  int max_evaluations;
  double initial_step;
};

OptimizeRun run_local(Context& context, const std::string& algorithm, const Eigen::VectorXd& u0,
                      const Tolerances& tolerances) {
  const auto n = static_cast<unsigned>(u0.size());
  const nlopt_algorithm kind = algorithm == "LN_BOBYQA" ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA;
  const NloptApi& api = nlopt();
  std::unique_ptr<nlopt_opt_s, decltype(api.destroy)> opt(api.create(kind, n), api.destroy);
  if (!opt) throw ComputationError("NLopt could not create the " + algorithm + " optimiser");
  context.opt = opt.get();
  context.evaluations = 0;
  context.failure.clear();
  context.seen.clear();
  const Family& family = *context.family;
  const OptimizeOptions& options = *context.options;
  api.set_lower_bounds1(opt.get(), 0.0);
  api.set_upper_bounds1(opt.get(), 1.0);
  api.set_max_objective(opt.get(), objective_callback, &context);
  if (family.needs_window_constraint) {
    api.add_inequality_constraint(opt.get(), window_callback, &context, 1e-9);
  }
  if (options.no_tipover) {
    api.add_inequality_constraint(opt.get(), tipover_callback, &context, 0.0);
  }
  if (options.no_collision) {
    api.add_inequality_constraint(opt.get(), collision_callback, &context, 0.0);
  }
  api.set_xtol_abs1(opt.get(), tolerances.xtol);
  api.set_ftol_rel(opt.get(), tolerances.ftol_rel);
  api.set_maxeval(opt.get(), tolerances.max_evaluations);
  api.set_initial_step1(opt.get(), tolerances.initial_step);

  std::vector<double> u(u0.data(), u0.data() + u0.size());
  for (double& value : u) value = std::clamp(value, 0.0, 1.0);
  double f = 0.0;
  const nlopt_result code = api.optimize(opt.get(), u.data(), &f);

  OptimizeRun run;
  run.clockwise = context.clockwise;
  run.initial = family.natural(u0.data());
  run.final = family.natural(u.data());
  run.evaluations = context.evaluations;
  run.objective = f;
  run.nlopt_result = static_cast<int>(code);
  run.result = describe_nlopt(code, tolerances.max_evaluations);
  run.converged = converged_code(code) && context.failure.empty();
  run.failure = context.failure;
  if (run.failure.empty() && code < 0) run.failure = run.result;
  if (run.failure.empty() && !std::isfinite(f)) run.failure = "non-finite objective at the end";
  if (!run.failure.empty()) return run;

  // Feasibility at the end point; COBYLA's may lie just outside a constraint, and then the best
  // evaluated point inside every constraint stands for the run (said in `note`).
  const double window_tolerance =
      kWindowTolerance * std::min(options.window_r1[1] - options.window_r1[0],
                                  options.window_r2[1] - options.window_r2[0]);
  auto violation = [&](const Eigen::VectorXd& x) -> std::string {
    const FourierGait gait = family.gait(x, context.clockwise);
    const double excess = window_excess(gait, options);
    if (excess > window_tolerance) {
      return "the loop leaves the search window by " + format_number(excess);
    }
    if (options.no_tipover) {
      const double share =
          tipover_fraction(*context.model, gait, options.tipover_samples, context.workspace);
      if (share > 0.0) {
        return "the loop tips over for " + format_number(share) + " of the cycle (" +
               std::to_string(options.tipover_samples) + " phases)";
      }
    }
    if (options.no_collision) {
      const double share =
          collision_fraction(*context.model, gait, options.tipover_samples, context.workspace);
      if (share > 0.0) {
        return "the body crosses itself for " + format_number(share) + " of the cycle (" +
               std::to_string(options.tipover_samples) + " phases)";
      }
    }
    return "";
  };
  const std::string outside = violation(run.final);
  if (!outside.empty()) {
    const std::vector<double>* best = nullptr;
    double best_value = -std::numeric_limits<double>::infinity();
    for (const auto& [point, record] : context.seen) {
      const bool inside = std::isfinite(record.objective) &&
                          (!family.needs_window_constraint || record.window <= window_tolerance) &&
                          (!options.no_tipover || record.tipover == 0.0) &&
                          (!options.no_collision || record.collision == 0.0);
      if (inside && record.objective > best_value) {
        best = &point;
        best_value = record.objective;
      }
    }
    if (!best) {
      run.failure = outside + " and no evaluated point satisfied the constraints";
      return run;
    }
    run.final = family.natural(best->data());
    run.objective = best_value;
    run.note = "the end point was infeasible (" + outside +
               "); the best evaluated feasible point is reported";
  }
  run.feasible = true;
  return run;
}

void check_options(const Model& model, const OptimizeOptions& options) {
  if (model.body.shape_dim() != 2) {
    throw InputError(model.name + ": optimize needs a 2-D shape space, the model has " +
                     std::to_string(model.body.shape_dim()) + " shape coordinates");
  }
  if (options.objective == OptimizeObjective::stokes && model.limbs.depends_on_phase()) {
    throw InputError(model.name +
                     ": the contact schedule depends on the gait's phase, so there is no height "
                     "function for the Stokes objective; use the exact objective");
  }
  check_optimize_options(options);
}

std::string range_text(const std::array<double, 2>& range) {
  return "[" + format_number(range[0]) + ", " + format_number(range[1]) + "]";
}

// The largest semi-major axis a of an ellipse of flatness σ at `angle` (degrees) whose extent
// from its centre stays within the half-widths x and y: its extents are a√(σ² + (1 − σ²)cos²θ)
// along r₁ and a√(1 − (1 − σ²)cos²θ) along r₂. A free angle takes the best θ (then a² (1 + σ²)
// ≤ x² + y², σa ≤ x and σa ≤ y), a free σ its smallest value, 0.
double largest_ellipse(double x, double y, std::optional<double> sigma,
                       std::optional<double> angle) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double s2 = sigma ? *sigma * *sigma : 0.0;
  const auto limit = [](double half_width, double scale) {
    return scale > 0.0 ? half_width / std::sqrt(scale) : kInfinity;
  };
  if (angle) {
    const double c = std::pow(std::cos(*angle * std::numbers::pi / 180.0), 2);
    return std::min(limit(x, s2 + (1.0 - s2) * c), limit(y, 1.0 - (1.0 - s2) * c));
  }
  return std::min({std::sqrt((x * x + y * y) / (1.0 + s2)), limit(x, s2), limit(y, s2)});
}

}  // namespace

OptimizeOptionError::OptimizeOptionError(std::string parameter, std::string detail)
    : InputError("optimize: " + detail),
      parameter_(std::move(parameter)),
      detail_(std::move(detail)) {}

void check_optimize_options(const OptimizeOptions& options) {
  auto require = [](bool ok, const char* parameter, const std::string& detail) {
    if (!ok) throw OptimizeOptionError(parameter, detail);
  };
  require(options.starts >= 1, "starts", "starts must be >= 1");
  require(options.harmonics >= 1, "harmonics", "harmonics must be >= 1");
  require(options.field_points >= 4, "field_points", "the Stokes field needs >= 4 points per axis");
  const auto& window1 = options.window_r1;
  const auto& window2 = options.window_r2;
  require(window1[0] < window1[1] && window2[0] < window2[1], "window",
          "the search window is empty");
  require(std::isfinite(window1[1] - window1[0]) && std::isfinite(window2[1] - window2[0]),
          "window",
          "the search window r1 " + range_text(window1) + ", r2 " + range_text(window2) +
              " is not finite");
  require(options.amplitude[0] > 0.0 && options.amplitude[0] <= options.amplitude[1] &&
              std::isfinite(options.amplitude[1]),
          "amplitude", "amplitude bounds must satisfy 0 < min <= max");
  require(options.max_evaluations >= 1 && options.polish_evaluations >= 1, "max_evaluations",
          "evaluation limits must be >= 1");
  const auto& fixed = options.fixed;
  if (fixed[0])
    require(*fixed[0] > 0.0 && std::isfinite(*fixed[0]), "fixed.a", "a fixed a must be > 0");
  if (fixed[1]) {
    require(*fixed[1] >= 0.0 && *fixed[1] <= 1.0, "fixed.sigma", "a fixed sigma must be in [0, 1]");
  }
  if (fixed[2]) require(std::isfinite(*fixed[2]), "fixed.angle", "a fixed angle must be finite");
  const bool ellipse = options.family == GaitFamily::ellipse;
  require(ellipse || (!fixed[0] && !fixed[1] && !fixed[2]), "fixed",
          "a Fourier family fixes only the centre (cx, cy)");
  const auto free = static_cast<int>(std::count(fixed.begin(), fixed.end(), std::nullopt));
  require(!ellipse || free > 0, "fixed", "every ellipse parameter is fixed: nothing to optimise");

  // A fixed centre inside the window, and room around it for the smallest loop allowed.
  const std::array<const std::array<double, 2>*, 2> windows = {&window1, &window2};
  for (std::size_t axis = 0; axis < 2; ++axis) {
    const auto& centre = fixed[3 + axis];
    const auto& window = *windows[axis];
    if (!centre) continue;
    require(window[0] <= *centre && *centre <= window[1], axis == 0 ? "fixed.cx" : "fixed.cy",
            std::string(axis == 0 ? "cx = " : "cy = ") + format_number(*centre) +
                " is outside the search window's r" + std::to_string(axis + 1) + " range " +
                range_text(window));
  }
  const double tolerance =
      kWindowTolerance * std::min(window1[1] - window1[0], window2[1] - window2[0]);
  auto room = [&](std::size_t axis) {
    const auto& window = *windows[axis];
    const auto& centre = fixed[3 + axis];
    return (centre ? std::min(*centre - window[0], window[1] - *centre)
                   : 0.5 * (window[1] - window[0])) +
           tolerance;
  };
  // Fourier loops start as ellipses of a >= amplitude[0]; their coefficients may shrink to a
  // segment of any direction.
  const std::optional<double> sigma = ellipse ? fixed[1] : std::nullopt;
  const std::optional<double> angle = ellipse ? fixed[2] : std::nullopt;
  const double largest = largest_ellipse(room(0), room(1), sigma, angle);
  const bool a_fixed = ellipse && fixed[0];
  const double smallest = a_fixed ? *fixed[0] : options.amplitude[0];
  if (smallest > largest) {
    std::string given = "centre ";
    given += fixed[3] ? "cx = " + format_number(*fixed[3]) : "cx free";
    given += fixed[4] ? ", cy = " + format_number(*fixed[4]) : ", cy free";
    if (sigma) given += ", sigma = " + format_number(*sigma);
    if (angle) given += ", angle = " + format_number(*angle) + " deg";
    require(false, a_fixed ? "fixed.a" : "amplitude",
            std::string(a_fixed ? "a = " : "the smallest amplitude a = ") +
                format_number(smallest) + " exceeds " + format_number(largest) +
                ", the largest semi-major axis of an ellipse inside the search window r1 " +
                range_text(window1) + ", r2 " + range_text(window2) + " (" + given + ")");
  }
}

HeightInterpolant::HeightInterpolant(const Field& field) : grid_(field.grid) {
  for (auto& values : values_) values.resize(grid_.points1, grid_.points2);
  for (int j = 0; j < grid_.points2; ++j) {
    for (int i = 0; i < grid_.points1; ++i) {
      const Eigen::Vector3d& h =
          field.points[static_cast<std::size_t>(j * grid_.points1 + i)].height.total;
      for (int c = 0; c < 3; ++c) values_[static_cast<std::size_t>(c)](i, j) = h[c];
    }
  }
}

Eigen::Vector3d HeightInterpolant::operator()(const Eigen::Vector2d& r) const {
  const auto [i, s] = locate_cell(r.x(), grid_.r1, grid_.points1);
  const auto [j, t] = locate_cell(r.y(), grid_.r2, grid_.points2);
  const auto wi = cubic_weights(s);
  const auto wj = cubic_weights(t);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int b = 0; b < 4; ++b) {
    const int jj = std::clamp(j - 1 + b, 0, grid_.points2 - 1);
    for (int a = 0; a < 4; ++a) {
      const int ii = std::clamp(i - 1 + a, 0, grid_.points1 - 1);
      const double w = wi[static_cast<std::size_t>(a)] * wj[static_cast<std::size_t>(b)];
      for (int c = 0; c < 3; ++c) out[c] += w * values_[static_cast<std::size_t>(c)](ii, jj);
    }
  }
  return out;
}

Eigen::Vector3d HeightInterpolant::stokes(const FourierGait& gait, int radial, int angular) const {
  UNDULATE_ASSERT(gait.shape_dim() == 2, "the Stokes integral needs a 2-D loop");
  std::vector<double> nodes;
  std::vector<double> weights;
  gauss_legendre(radial, nodes, weights);
  const Eigen::Vector2d centre = gait.offset();
  const double dphi = kTwoPi / angular;
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int i = 0; i < angular; ++i) {
    const Eigen::Vector2d edge = gait.shape(i * dphi) - centre;
    const Eigen::Vector2d tangent = gait.velocity(i * dphi);
    // The cone map of stokes_estimate: area element ρ (r − c) × r' dρ dφ, signed.
    const double cross = (edge.x() * tangent.y() - edge.y() * tangent.x()) * dphi;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      total += (*this)(centre + nodes[k] * edge) * (weights[k] * nodes[k] * cross);
    }
  }
  return total;
}

FourierGait ellipse_from_parameters(const std::array<double, 5>& parameters, bool clockwise) {
  return ellipse_gait(Eigen::Vector2d(parameters[3], parameters[4]), parameters[0], parameters[1],
                      parameters[2], clockwise, "ellipse");
}

double path_length(const FourierGait& gait, int samples) {
  double length = 0.0;
  for (int i = 0; i < samples; ++i) length += gait.velocity(kTwoPi * i / samples).norm();
  return length * kTwoPi / samples;
}

OptimizeOptions default_optimize_options(const Model& model) {
  OptimizeOptions options;
  options.window_r1 = model.field.r1;
  options.window_r2 = model.field.r2;
  const double half =
      0.5 * std::min(model.field.r1[1] - model.field.r1[0], model.field.r2[1] - model.field.r2[0]);
  options.amplitude = {0.05 * half, half};
  options.fixed[3] = 0.5 * (model.field.r1[0] + model.field.r1[1]);
  options.fixed[4] = 0.5 * (model.field.r2[0] + model.field.r2[1]);
  return options;
}

OptimizeSummary optimize_gait(const Model& described, const OptimizeOptions& options) {
  // The search integrates a field of H: the search, the polish and the report all use the
  // fields' quadrature, so their numbers agree.
  const Model model = resolve_quadrature(described, Model::TrunkQuadrature::split_segments);
  check_options(model, options);
  nlopt();  // a missing NLopt is found before the field is computed
  const Family family = make_family(options);
  OptimizeSummary summary;
  summary.parameters = family.names;
  summary.lower.assign(family.lower.data(), family.lower.data() + family.lower.size());
  summary.upper.assign(family.upper.data(), family.upper.data() + family.upper.size());
  const bool constrained =
      family.needs_window_constraint || options.no_tipover || options.no_collision;
  summary.algorithm = constrained ? "LN_COBYLA" : "LN_BOBYQA";

  // The Stokes stage's field: H once on the window, in parallel.
  std::optional<HeightInterpolant> interpolant;
  if (!model.limbs.depends_on_phase()) {
    const FieldGrid grid{options.window_r1, options.window_r2, options.field_points,
                         options.field_points};
    ConnectionOptions connection = options.report.connection;
    connection.linearity_directions = 0;
    const Field field = compute_field(model, grid, connection, options.on_field_point);
    summary.field_stats = field.stats;
    interpolant.emplace(field);
  }

  Context context;
  context.model = &model;
  context.options = &options;
  context.family = &family;
  context.interpolant = interpolant ? &*interpolant : nullptr;
  const std::vector<bool> directions =
      options.clockwise ? std::vector<bool>{*options.clockwise} : std::vector<bool>{true, false};
  const Tolerances search{options.xtol, options.ftol_rel, options.max_evaluations, 0.1};
  for (int start = 0; start < options.starts; ++start) {
    for (const bool clockwise : directions) {
      context.clockwise = clockwise;
      OptimizeRun run = run_local(context, summary.algorithm,
                                  start_point(family, options, start, clockwise), search);
      run.stage = "start";
      run.index = start;
      summary.total_evaluations += run.evaluations;
      summary.runs.push_back(std::move(run));
      if (options.on_run) options.on_run();
    }
  }

  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < summary.runs.size(); ++i) {
    const OptimizeRun& run = summary.runs[i];
    if (run.converged && run.feasible && (!best || run.objective > summary.runs[*best].objective)) {
      best = i;
    }
  }
  if (!best) {
    const OptimizeRun& first = summary.runs.front();
    summary.message = "no start converged to a feasible optimum (" +
                      std::to_string(summary.runs.size()) +
                      " runs); start 0: " + (first.failure.empty() ? first.result : first.failure);
    return summary;
  }
  summary.success = true;

  // The exact polish of the best start (with a Stokes stage; without one the starts were exact).
  if (options.objective == OptimizeObjective::exact && interpolant) {
    const OptimizeRun from = summary.runs[*best];  // a copy: runs grows below
    context.clockwise = from.clockwise;
    context.interpolant = nullptr;
    OptimizeRun polish =
        run_local(context, summary.algorithm, family.scaled(from.final),
                  {options.polish_xtol, options.polish_ftol_rel, options.polish_evaluations, 0.02});
    polish.stage = "polish";
    polish.index = static_cast<int>(*best);
    summary.total_evaluations += polish.evaluations;
    summary.runs.push_back(std::move(polish));
    if (options.on_run) options.on_run();
    const OptimizeRun& done = summary.runs.back();
    if (done.converged && done.feasible) {
      best = summary.runs.size() - 1;
    } else {
      summary.success = false;
      summary.message = "the exact polish of start " + std::to_string(from.index) +
                        " did not converge: " + (done.failure.empty() ? done.result : done.failure);
    }
  }

  const OptimizeRun& chosen = summary.runs[*best];
  summary.best = best;
  summary.parameters_at_optimum = chosen.final;
  summary.clockwise = chosen.clockwise;
  summary.objective = chosen.objective;
  const FourierGait gait = family.gait(chosen.final, chosen.clockwise);
  summary.gait = gait;
  summary.path_length = path_length(gait);
  if (interpolant) summary.interpolated_stokes = interpolant->stokes(gait);
  // Always recomputed exactly, whatever the objective.
  summary.displacement = gait_displacement(model, gait, options.report, context.workspace);
  if (!std::isfinite(summary.displacement.exact.x())) {
    summary.success = false;
    summary.message = "the optimum's exact displacement is not finite";
  }
  if (summary.success) {
    summary.message = std::string(chosen.stage == "polish" ? "exact polish " : "start ") +
                      std::to_string(chosen.index) + ": " + chosen.result;
  }
  return summary;
}

}  // namespace undulate::mechanics
