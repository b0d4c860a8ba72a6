#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "undulate/core/se2.hpp"
#include "undulate/mechanics/contact.hpp"

namespace undulate::mechanics {

/// Options of the quasi-static force-balance solve (science.md §4).
struct SolverOptions {
  /// Converged when max |net force|, |net torque| ≤ tolerance × total contact weight
  /// (rate-independent laws, solved for a unit shape velocity).
  double tolerance = 1e-11;
  int max_iterations = 60;
  /// ε in û = v/√(|v|² + ε²), relative to the body speed: the solve normalises |ṙ| to 1.
  double regulariser = 1e-3;
  /// Whether SolverSummary::jacobian must be ∂F/∂ξ at the solution. If not (the linearity
  /// diagnostic's solves, which only need ξ), a step is first confirmed by its residual alone and
  /// taken if it converges or cuts the residual tenfold, and the next reuses the same Jacobian
  /// (chord steps), which is evaluated afresh only when they stop contracting (a refresh counts
  /// as an iteration); the summary's Jacobian is zero when the last step was such a step.
  bool final_jacobian = true;
};

enum class StopReason {
  /// Linear law: one exact linear solve.
  linear_solve,
  converged,
  zero_shape_velocity,
  max_iterations,
  /// Newton and the Levenberg–Marquardt fallback could not reduce the residual.
  stalled,
  non_finite,
};
const char* describe(StopReason reason);

/// Why and how a single solve stopped.
struct SolverSummary {
  bool converged = false;
  int iterations = 0;
  /// Final max-norm of (force, torque) relative to the total contact weight.
  double residual = 0.0;
  StopReason reason = StopReason::converged;
  bool used_fallback = false;
  /// ∂F/∂ξ at the returned ξ of the solve for the unit shape velocity ṙ/|ṙ| (nonlinear laws,
  /// from the last Newton or fallback step; zero for linear laws, and where the last step was
  /// confirmed by its residual alone, SolverOptions::final_jacobian).
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
};

/// Totals over many solves, reported with every field and gait.
struct SolverStats {
  long solves = 0;
  long iterations = 0;
  long fallbacks = 0;
  long failures = 0;
  int max_iterations = 0;
  double worst_residual = 0.0;

  void add(const SolverSummary& summary);
  void merge(const SolverStats& other);
};

/// Velocities of a group's points due to the shape change alone, (∂p/∂r) ṙ, and for segments
/// their angular velocities (∂θ/∂r) ṙ and the part of the velocity the law sees that they make,
/// column q: SegmentMaps::from_centre (v_q, Ω_q), so that (a₀, a₁, b₀, b₁) = from_twist ξ + offset.
struct GroupMotion {
  Eigen::Matrix2Xd linear;
  Eigen::VectorXd angular;
  Eigen::Matrix4Xd segment_offset;
};
/// One GroupMotion per contact group.
using ShapeMotion = std::vector<GroupMotion>;
void shape_motion(const ContactState& contacts, const Eigen::VectorXd& shape_velocity,
                  ShapeMotion& motion);

/// The law's response at one twist on each straight segment q of every segment group: its six
/// moments f_q (SegmentForce) and W_q = T_q ∂f_q/∂(a₀, a₁, b₀, b₁), the segment's wrench per unit
/// change of the velocity the law sees (3 × 4; T_q is SegmentMaps::to_wrench). Point groups keep
/// nothing. With it the force balance at a nearby shape moves the geometry and not the law
/// (linearised_force_balance).
struct ForceLinearisation {
  struct Group {
    std::vector<SegmentForce> moments;
    std::vector<Eigen::Matrix<double, 3, 4>> wrench_jacobian;
  };
  std::vector<Group> groups;
};

/// Net force and torque about the body origin over every group, F(ξ) = Σ_q (f_q, p_q × f_q), for
/// point velocities v_q = G_q ξ + motion_q, and optionally ∂F/∂ξ; with a `jacobian`, also the
/// segments' ForceLinearisation at ξ if `linearisation` is given (std::invalid_argument without).
void force_balance(const ContactState& contacts, const ShapeMotion& motion, const Twist& xi,
                   double epsilon, Eigen::Vector3d& residual, Eigen::Matrix3d* jacobian,
                   ForceLinearisation* linearisation = nullptr);

/// The force balance with each segment's law replaced by its linearisation at another state of
/// the same body (same groups and segments): Σ_q [T_q f_q⁰ + W_q⁰ a_q(ξ)] over segment groups,
/// with this state's T_q and a_q = from_twist ξ + segment_offset and the recorded f_q⁰, W_q⁰; point
/// groups' laws are evaluated (at regulariser `epsilon`). Its derivative in the shape at the
/// recorded state is F's, and it is smooth in the geometry alone, so a central difference of it
/// across r ± h e_i is ∂F/∂r_i to O(h²) without evaluating the segments' laws
/// (docs/mechanics.md "Connection, height function, linearity"). std::invalid_argument if the
/// linearisation's groups or segments are not this body's.
void linearised_force_balance(const ContactState& contacts, const ShapeMotion& motion,
                              const Twist& xi, double epsilon,
                              const ForceLinearisation& linearisation, Eigen::Vector3d& residual);

/// ∂F/∂r_axis of linearised_force_balance at the state its linearisation was recorded at (this
/// state, shape velocity ṙ, twist ξ), which is the force balance's own ∂F/∂r at fixed ξ, exactly:
/// the segments' moments f_q⁰ and W_q⁰ held, their maps and velocities differentiated through the
/// centres' positions (∂p/∂r and `rates`' Hessians), headings, the nodes' law tangents and the
/// weights; point groups' laws (feet) differentiated in their velocity, heading and weight, at
/// regulariser `epsilon` (docs/mechanics.md "Connection, height function, linearity").
/// std::invalid_argument if the linearisation or rates do not match this state.
Eigen::Vector3d linearised_force_balance_shape_derivative(
    const ContactState& contacts, const ContactRates& rates, const Eigen::VectorXd& shape_velocity,
    const Twist& xi, double epsilon, const ForceLinearisation& linearisation, int axis);

/// Body velocity ξ(r, ṙ) with zero net force and torque (science.md §4) for the contact groups
/// of one shape. Linear laws: one linear solve. Otherwise: Newton with the analytic Jacobian and
/// a backtracking line search, then Levenberg–Marquardt if Newton stalls. Never hides a failure:
/// `summary.converged` is false and `summary.reason` says why.
/// `at_solution`, if given (with `options.final_jacobian`), receives the ForceLinearisation at
/// the solution for the unit shape velocity ṙ/|ṙ| (rate-independent laws).
Twist solve_body_velocity(const ContactState& contacts, const Eigen::VectorXd& shape_velocity,
                          const SolverOptions& options, SolverSummary& summary,
                          const Twist* initial_guess = nullptr,
                          ForceLinearisation* at_solution = nullptr);

/// Exact local connection of a linear model, A = −K⁻¹C with K = ∂F/∂ξ, C = ∂F/∂ṙ.
Eigen::Matrix3Xd linear_connection(const ContactState& contacts);

/// dA = ∂A₂/∂r₁ − ∂A₁/∂r₂ of a linear model's connection A (3 × 2, A = −K⁻¹C at this state) at a
/// 2-D shape, exact: differentiating K A + C = 0 gives dA = −K⁻¹ Σ_q [∂₁(Gᵀ W V₂) − ∂₂(Gᵀ W V₁)]
/// at fixed A, with V_j = G A_j + ∂p/∂r_j a point's velocity and W its drag; the positions'
/// second derivatives cancel, leaving ∂p/∂r and the tangents' ∂θ/∂r (docs/mechanics.md
/// "Connection, height function, linearity"). One contact group, whose weights do not depend on the
/// shape (a limbless model); `connection` is used as given, so it must be this state's A.
Eigen::Vector3d linear_exterior_derivative(const ContactState& contacts,
                                           const Eigen::Matrix3Xd& connection);

}  // namespace undulate::mechanics
