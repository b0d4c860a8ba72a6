#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics/gait.hpp"
#include "undulate/mechanics/model.hpp"

/// Optimal gaits (docs/mechanics.md "Optimal gaits"): the loop of a family that maximises the
/// forward displacement per cycle, by a derivative-free local optimiser (NLopt) from several
/// deterministic starts. Ceres style: OptimizeOptions in, OptimizeSummary out.
namespace undulate::mechanics {

/// H = (H_x, H_y, H_θ) sampled on a field's grid and interpolated by bicubic (Keys, a = −½) cubic
/// convolution; outside the grid the nearest edge values are used.
class HeightInterpolant {
 public:
  explicit HeightInterpolant(const Field& field);
  Eigen::Vector3d operator()(const Eigen::Vector2d& r) const;
  /// ∬H over a 2-D loop with stokes_estimate's cone quadrature (`radial` Gauss–Legendre nodes ×
  /// `angular` phases), H interpolated: microseconds instead of a solve per node.
  Eigen::Vector3d stokes(const FourierGait& gait, int radial = 12, int angular = 96) const;

 private:
  FieldGrid grid_;
  std::array<Eigen::MatrixXd, 3> values_;  // points1 × points2 per component
};

enum class GaitFamily { ellipse, fourier };
enum class OptimizeObjective {
  /// ∬H_x over the loop, H interpolated from one field computed on the search window.
  stokes,
  /// The exact displacement: the Stokes multi-start, then its best start polished with exact_x.
  exact,
};

/// The ellipse family's parameters, in this order: semi-major axis a, flatness σ, orientation of
/// the major axis (degrees from the r₁ axis), centre (c₁, c₂).
inline constexpr std::array<const char*, 5> kEllipseParameters = {"a", "sigma", "angle", "cx",
                                                                  "cy"};

struct OptimizeOptions {
  GaitFamily family = GaitFamily::ellipse;
  /// Fourier family: harmonics K (parameters c₀ when free, then a_k, b_k for k = 1 … K).
  int harmonics = 1;
  OptimizeObjective objective = OptimizeObjective::exact;
  /// Maximise exact_x (or ∬H_x) divided by the loop's length ∮|r'(φ)|dφ in shape space.
  bool per_path_length = false;
  /// Deterministic starts (Halton points in the free parameters' box).
  int starts = 8;
  /// The search window: every loop stays inside it (an inequality constraint when the bounds do
  /// not already guarantee it, satisfied to 0.2 % of the window's width), and the Stokes
  /// objective's field covers it.
  std::array<double, 2> window_r1{-1.0, 1.0};
  std::array<double, 2> window_r2{-1.0, 1.0};
  /// Bounds of the amplitude: the ellipse's a; for Fourier loops every a_k, b_k lies in
  /// [−upper, upper].
  std::array<double, 2> amplitude{0.1, 1.0};
  /// Fixed ellipse parameters (kEllipseParameters order), nullopt = free. Fourier loops use only
  /// the centre (cx, cy) = c₀.
  std::array<std::optional<double>, 5> fixed{std::nullopt, std::nullopt, std::nullopt, 0.0, 0.0};
  /// Ellipse direction: clockwise by default (a head-to-tail wave on the serpenoid basis);
  /// nullopt = free (every start is run in both directions).
  std::optional<bool> clockwise = true;
  /// Constraint tipover_fraction(model, gait, tipover_samples) = 0 (the same 1000 phases as
  /// gait.json's tip-over share by default), checked again at each run's end point.
  bool no_tipover = false;
  int tipover_samples = 1000;
  /// Constraint collision_fraction(model, gait, tipover_samples) = 0: no two non-adjacent
  /// segments of the body cross at any of the sampled phases (field.csv's `collision`).
  bool no_collision = false;
  /// Grid of the Stokes objective's field (points per axis over the window).
  int field_points = 101;
  /// NLopt stopping criteria per start: |Δu| ≤ xtol for the parameters scaled to [0, 1] over
  /// their bounds, |Δf| ≤ ftol_rel·|f|, at most max_evaluations objective evaluations.
  double xtol = 1e-6;
  double ftol_rel = 1e-8;
  int max_evaluations = 400;
  /// The exact polish: looser tolerances (the integration's own error is ~1e-7) and fewer steps.
  double polish_xtol = 1e-4;
  double polish_ftol_rel = 1e-6;
  int polish_evaluations = 150;
  /// Integration of the exact objective (the final evaluation uses `report`).
  LieIntegrationOptions objective_integration{LieScheme::magnus4, 400};
  /// The optimum's final evaluation: exact (with its error estimate), linear and Stokes.
  GaitOptions report;
  /// Called once per finished field point (progress), and after each start or polish.
  std::function<void()> on_field_point;
  std::function<void()> on_run;
};

/// Options with the window and amplitude bounds from the model's field window: a ∈ [0.05 h, h],
/// h the smaller half-width of the window.
OptimizeOptions default_optimize_options(const Model& model);

/// A value of OptimizeOptions that no search can use: an InputError "optimize: DETAIL" whose
/// parameter() names the field at fault ("starts", "amplitude", "fixed.cx", "window", …), so that
/// a front end can name its own flag for it (`undulate optimize` names `--fix cx=…`).
class OptimizeOptionError : public InputError {
 public:
  OptimizeOptionError(std::string parameter, std::string detail);
  const std::string& parameter() const { return parameter_; }
  /// The message without its "optimize: " prefix; it begins with the parameter and its value.
  const std::string& detail() const { return detail_; }

 private:
  std::string parameter_;
  std::string detail_;
};

/// The options' own consistency, without a model (optimize_gait checks it first): the counts
/// (starts, evaluations, steps), a finite non-empty window, the amplitude bounds, the fixed values,
/// and that the window can hold a loop of the family: a fixed centre inside the window, and the
/// smallest a
/// (`amplitude[0]`, or a fixed a) no larger than the largest semi-major axis of an ellipse with
/// the fixed σ, angle and centre that stays inside it (to the window constraint's 0.2 %).
/// OptimizeOptionError naming the first parameter at fault.
void check_optimize_options(const OptimizeOptions& options);

/// One local optimisation: a start of the Stokes (or exact) search, or the exact polish.
struct OptimizeRun {
  std::string stage;  // "start" or "polish"
  int index = 0;
  bool clockwise = true;
  /// Free parameters at the start and at the end (the family's natural units).
  Eigen::VectorXd initial;
  Eigen::VectorXd final;
  int evaluations = 0;
  /// The objective at `final` (what this stage maximised).
  double objective = 0.0;
  /// NLopt's result code and what it means.
  int nlopt_result = 0;
  std::string result;
  bool converged = false;
  /// Inside the window (and upright with no_tipover, free of self-collision with no_collision)
  /// at `final`.
  bool feasible = false;
  /// Why the run failed, when it did (solve failure, non-finite value, no feasible point).
  std::string failure;
  /// Set when NLopt's end point was just outside a constraint and the best evaluated feasible
  /// point stands for the run instead.
  std::string note;
};

struct OptimizeSummary {
  /// "LN_BOBYQA" (bounds only) or "LN_COBYLA" (with the window, tip-over or collision
  /// constraint).
  std::string algorithm;
  /// Names of the free parameters, in the order of OptimizeRun::initial/final.
  std::vector<std::string> parameters;
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<OptimizeRun> runs;
  /// The run that gave the optimum (index into `runs`), when one did.
  std::optional<std::size_t> best;
  /// A converged, feasible optimum was found; otherwise `message` says why not.
  bool success = false;
  std::string message;
  /// The optimum (when best): its loop, the free parameters' values, the objective, the loop's
  /// length in shape space, and the final exact/linear/Stokes evaluation.
  std::optional<FourierGait> gait;
  Eigen::VectorXd parameters_at_optimum;
  bool clockwise = true;
  double objective = 0.0;
  double path_length = 0.0;
  GaitDisplacement displacement;
  /// The interpolated Stokes integral at the optimum (the objective's own estimate of ∬H).
  Eigen::Vector3d interpolated_stokes = Eigen::Vector3d::Zero();
  int total_evaluations = 0;
  SolverStats field_stats;
};

/// The ellipse of the family's parameters (a, σ, angle in degrees, cx, cy).
FourierGait ellipse_from_parameters(const std::array<double, 5>& parameters, bool clockwise);

/// The loop's length ∮|r'(φ)|dφ in shape space (trapezoid rule, spectrally accurate).
double path_length(const FourierGait& gait, int samples = 256);

/// Runs the multi-start search. InputError for a model without a 2-D shape space, a Stokes
/// objective on a model without a height function, or inconsistent options; ComputationError when
/// the field's solve fails. An optimiser that does not find a converged, feasible optimum returns
/// success = false with the reason (never a silent value).
OptimizeSummary optimize_gait(const Model& model, const OptimizeOptions& options);

}  // namespace undulate::mechanics
