#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/model.hpp"
#include "undulate/mechanics/solver.hpp"

namespace undulate::mechanics {

/// Options for the connection, its derivatives and the linearity diagnostic.
struct ConnectionOptions {
  /// Step h of the central differences used for dA (shape units): of the (linearised) force
  /// balance at fixed ξ for nonlinear odd smooth models on points or in a frame with an offset
  /// (implicit differentiation), of A(r ± h e_i) for the others; unused by limbless linear
  /// models and by segment bodies in a frame without offset under smooth odd laws, whose ∂F/∂r
  /// is exact.
  double derivative_step = 1e-4;
  /// Directions sampled by the linearity diagnostic (0 turns it off).
  int linearity_directions = 4;
};

/// Body velocity ξ(r, ṙ) at shape r (and gait phase fraction `phase`, which contact schedules
/// need); ComputationError naming r and ṙ if the solve fails.
Twist body_velocity(const Model& model, const Eigen::VectorXd& r, const Eigen::VectorXd& r_dot,
                    MechanicsWorkspace& workspace, const Twist* initial_guess = nullptr,
                    std::optional<double> phase = std::nullopt);

/// Local connection A(r), 3 × m, with ξ ≈ A(r) ṙ: A_j = ½[ξ(r, e_j) − ξ(r, −e_j)] (science.md §4;
/// exact for linear laws, where A = −K⁻¹C; one solve ξ(r, e_j) for an odd model). Note GSP writes ξ
/// = −Aṙ: undulate's A is −A_GSP. `hint`, a nearby connection, warm-starts the nonlinear solves.
/// Leaves the shape's contact state in `workspace`.
Eigen::Matrix3Xd local_connection(const Model& model, const Eigen::VectorXd& r,
                                  MechanicsWorkspace& workspace,
                                  const Eigen::Matrix3Xd* hint = nullptr,
                                  std::optional<double> phase = std::nullopt);

/// Height function (constraint curvature) at a 2-D shape, science.md §1:
/// H = dA + [A₁, A₂], dA = ∂A₂/∂r₁ − ∂A₁/∂r₂, differentiated at r (not across a grid): exact
/// for a limbless linear model (linear_exterior_derivative); for a nonlinear odd smooth one
/// dξ = −(∂F/∂ξ)⁻¹ ∂F/∂r at each solution, ∂F/∂r at fixed ξ of the force balance with the
/// segments' laws linearised at the solution, exact on segment bodies in a frame without offset
/// (linearised_force_balance_shape_derivative), else by central differences
/// (linearised_force_balance); central differences of A otherwise (docs/mechanics.md).
struct HeightFunction {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  Eigen::Vector3d exterior_derivative = Eigen::Vector3d::Zero();
  Eigen::Vector3d bracket = Eigen::Vector3d::Zero();
  /// ∂A/∂r₁ (3 × 2) where the implicit differentiation gives it at no extra solve (nonlinear odd
  /// smooth models; a grid row's solves extrapolate their starts with it), for one more ∂F/∂r₁
  /// than dA alone needs; empty otherwise.
  Eigen::Matrix3Xd derivative_r1;
};

/// ComputationError naming the model and r unless `connection` (A at r, from a solve) is finite.
void require_finite_connection(const Model& model, const Eigen::VectorXd& r,
                               const Eigen::Matrix3Xd& connection);

/// H at r given A(r) (m must be 2).
HeightFunction height_function(const Model& model, const Eigen::Vector2d& r,
                               const Eigen::Matrix3Xd& connection_at_r,
                               const ConnectionOptions& options, MechanicsWorkspace& workspace);

/// H of a limbless linear model from its contact state at r (as local_connection leaves it in the
/// workspace) and A(r), without evaluating the body again: dA by linear_exterior_derivative.
HeightFunction linear_height_function(const ContactState& contacts,
                                      const Eigen::Matrix3Xd& connection_at_r);

/// The linearity diagnostic's solutions at the last shapes of a line of equally spaced shapes (a
/// grid row), kept as each direction's deviation d = ξ(r, u) − A(r)u: the next shape's solves
/// start from A(r)u plus the deviation extrapolated by the polynomial through the last ones (up to
/// four: cubic; from one, d itself).
struct LinearityWarmStart {
  /// 3 × directions solved each, the last shape's first; at most kKept (more are not read).
  std::vector<Eigen::Matrix3Xd> deviations;
  /// How many shapes' deviations the extrapolation uses (and keeps).
  static constexpr std::size_t kKept = 4;

  void clear() { deviations.clear(); }
};

/// max over sampled unit directions u of |ξ(r, u) − A(r)u| / |ξ(r, u)| (science.md §4); 0 for
/// linear laws. `warm_start`, if given, starts the solves from the previous shapes' deviations
/// (those it holds for as many directions) and receives this shape's. The directions are solved
/// to a residual of 1e-8 of the weight (or the model's tolerance, if looser).
double linearity_error(const Model& model, const Eigen::VectorXd& r,
                       const Eigen::Matrix3Xd& connection_at_r, const ConnectionOptions& options,
                       MechanicsWorkspace& workspace, LinearityWarmStart* warm_start = nullptr);

/// linearity_error from shape r's contact state already in `workspace` (as local_connection
/// leaves it), without evaluating the body again; std::invalid_argument if the workspace holds
/// another shape's state.
double linearity_error_at_state(const Model& model, const Eigen::VectorXd& r,
                                const Eigen::Matrix3Xd& connection_at_r,
                                const ConnectionOptions& options, MechanicsWorkspace& workspace,
                                LinearityWarmStart* warm_start = nullptr);

}  // namespace undulate::mechanics
