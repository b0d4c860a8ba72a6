#pragma once

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "undulate/core/se2.hpp"
#include "undulate/mechanics/body.hpp"
#include "undulate/mechanics/force_law.hpp"

namespace undulate::mechanics {

/// Options of the quasi-static force-balance solve (science.md §4).
struct SolverOptions {
  /// Converged when max |net force|, |net torque| ≤ tolerance × total contact weight
  /// (rate-independent laws, solved for a unit shape velocity).
  double tolerance = 1e-11;
  int max_iterations = 60;
  /// ε in û = v/√(|v|² + ε²), relative to the body speed: the solve normalises |ṙ| to 1.
  double regulariser = 1e-3;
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
  nlohmann::json to_json() const;
};

/// Net force and torque about the body origin, F(ξ) = Σ_q (f_q, p_q × f_q), for element velocities
/// v_q = G_q ξ + shape_part_q, and optionally ∂F/∂ξ.
void force_balance(const ForceLaw& law, const BodyState& state, const Eigen::Matrix2Xd& shape_part,
                   const Twist& xi, double epsilon, Eigen::Vector3d& residual,
                   Eigen::Matrix3d* jacobian);

/// Body velocity ξ(r, ṙ) with zero net force and torque (science.md §4) at the shape whose contact
/// points are `state`. Viscous: one linear solve. Rate-independent: Newton with the analytic
/// Jacobian and a backtracking line search, then Levenberg–Marquardt if Newton stalls. Never
/// hides a failure: `summary.converged` is false and `summary.reason` says why.
Twist solve_body_velocity(const ForceLaw& law, const BodyState& state,
                          const Eigen::VectorXd& shape_velocity, const SolverOptions& options,
                          SolverSummary& summary, const Twist* initial_guess = nullptr);

/// Exact local connection of a linear (viscous) law, A = −K⁻¹C with K = ∂F/∂ξ, C = ∂F/∂ṙ.
Eigen::Matrix3Xd viscous_connection(const ViscousLaw& law, const BodyState& state);

}  // namespace undulate::mechanics
