#include "undulate/mechanics/solver.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

double max_norm(const Eigen::Vector3d& v) {
  return v.cwiseAbs().maxCoeff();
}

// G_q = [[1, 0, −p_y], [0, 1, p_x]]: element velocity per unit body twist.
Eigen::Matrix<double, 2, 3> twist_to_point(const Eigen::Vector2d& p) {
  Eigen::Matrix<double, 2, 3> g;
  g << 1.0, 0.0, -p.y(), 0.0, 1.0, p.x();
  return g;
}

template <class Law>
void balance(const Law& law, const BodyState& state, const Eigen::Matrix2Xd& shape_part,
             const Twist& xi, double epsilon, Eigen::Vector3d& residual,
             Eigen::Matrix3d* jacobian) {
  residual.setZero();
  if (jacobian != nullptr) jacobian->setZero();
  for (int q = 0; q < state.size(); ++q) {
    const Eigen::Vector2d p = state.position.col(q);
    const Eigen::Vector2d v(xi.x - xi.theta * p.y() + shape_part(0, q),
                            xi.y + xi.theta * p.x() + shape_part(1, q));
    const ElementForce f = law.evaluate(v, state.tangent.col(q), state.length(q), epsilon);
    residual +=
        Eigen::Vector3d(f.force.x(), f.force.y(), p.x() * f.force.y() - p.y() * f.force.x());
    if (jacobian != nullptr) {
      const auto g = twist_to_point(p);
      *jacobian += g.transpose() * f.jacobian * g;
    }
  }
}

// Linear viscous solve ξ = −K⁻¹ c for an arbitrary anisotropy (also the Newton initial guess).
Twist viscous_solve(const ViscousLaw& law, const BodyState& state,
                    const Eigen::Matrix2Xd& shape_part) {
  Eigen::Vector3d offset;
  Eigen::Matrix3d stiffness;
  balance(law, state, shape_part, Twist{}, 0.0, offset, &stiffness);
  return Twist::from_vector(-stiffness.partialPivLu().solve(offset));
}

double anisotropy(const ForceLaw& law) {
  if (const auto* c = std::get_if<CoulombLaw>(&law)) return c->mu_t / c->mu_f;
  if (const auto* g = std::get_if<GranularLaw>(&law)) {
    return (g->c_s * g->gamma0 / std::sqrt(1.0 + g->gamma0 * g->gamma0) + g->c_f) / g->c_f;
  }
  return std::get<ViscousLaw>(law).drag_ratio;
}

}  // namespace

const char* describe(StopReason reason) {
  switch (reason) {
    case StopReason::linear_solve:
      return "linear solve";
    case StopReason::converged:
      return "converged";
    case StopReason::zero_shape_velocity:
      return "zero shape velocity";
    case StopReason::max_iterations:
      return "iteration limit reached";
    case StopReason::stalled:
      return "no further decrease of the residual (Newton and fallback)";
    case StopReason::non_finite:
      return "non-finite residual";
  }
  return "unknown";
}

void SolverStats::add(const SolverSummary& summary) {
  ++solves;
  iterations += summary.iterations;
  fallbacks += summary.used_fallback ? 1 : 0;
  failures += summary.converged ? 0 : 1;
  max_iterations = std::max(max_iterations, summary.iterations);
  worst_residual = std::max(worst_residual, summary.residual);
}

void SolverStats::merge(const SolverStats& other) {
  solves += other.solves;
  iterations += other.iterations;
  fallbacks += other.fallbacks;
  failures += other.failures;
  max_iterations = std::max(max_iterations, other.max_iterations);
  worst_residual = std::max(worst_residual, other.worst_residual);
}

nlohmann::json SolverStats::to_json() const {
  return {{"solves", solves},
          {"mean_iterations",
           solves ? static_cast<double>(iterations) / static_cast<double>(solves) : 0.0},
          {"max_iterations", max_iterations},
          {"fallbacks", fallbacks},
          {"failures", failures},
          {"worst_relative_residual", worst_residual}};
}

void force_balance(const ForceLaw& law, const BodyState& state, const Eigen::Matrix2Xd& shape_part,
                   const Twist& xi, double epsilon, Eigen::Vector3d& residual,
                   Eigen::Matrix3d* jacobian) {
  std::visit([&](const auto& l) { balance(l, state, shape_part, xi, epsilon, residual, jacobian); },
             law);
}

Eigen::Matrix3Xd viscous_connection(const ViscousLaw& law, const BodyState& state) {
  const int m = static_cast<int>(state.position_jacobian.cols());
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();
  Eigen::Matrix3Xd coupling = Eigen::Matrix3Xd::Zero(3, m);
  for (int q = 0; q < state.size(); ++q) {
    const auto g = twist_to_point(state.position.col(q));
    const Eigen::Vector2d t = state.tangent.col(q);
    const Eigen::Vector2d n(-t.y(), t.x());
    const Eigen::Matrix2d drag =
        -state.length(q) * (t * t.transpose() + law.drag_ratio * n * n.transpose());
    const Eigen::Matrix<double, 3, 2> gd = g.transpose() * drag;
    stiffness.noalias() += gd * g;
    for (int j = 0; j < m; ++j) {
      coupling.col(j).noalias() += gd * Eigen::Vector2d(state.position_jacobian(2 * q, j),
                                                        state.position_jacobian(2 * q + 1, j));
    }
  }
  return -stiffness.partialPivLu().solve(coupling);
}

Twist solve_body_velocity(const ForceLaw& law, const BodyState& state,
                          const Eigen::VectorXd& shape_velocity, const SolverOptions& options,
                          SolverSummary& summary, const Twist* initial_guess) {
  summary = SolverSummary{};
  const double speed = shape_velocity.norm();
  if (speed == 0.0) {
    summary.converged = true;
    summary.reason = StopReason::zero_shape_velocity;
    return {};
  }
  if (const auto* viscous = std::get_if<ViscousLaw>(&law)) {
    const Eigen::Matrix2Xd shape_part =
        (state.position_jacobian * shape_velocity).reshaped(2, state.size());
    const Twist xi = viscous_solve(*viscous, state, shape_part);
    Eigen::Vector3d residual;
    force_balance(law, state, shape_part, xi, 0.0, residual, nullptr);
    summary.converged = true;
    summary.reason = StopReason::linear_solve;
    summary.residual = max_norm(residual) / (state.length.sum() * speed);
    return xi;
  }

  // Rate-independent laws are homogeneous of degree 1 in ṙ: solve for the unit direction.
  const Eigen::VectorXd direction = shape_velocity / speed;
  const Eigen::Matrix2Xd shape_part =
      (state.position_jacobian * direction).reshaped(2, state.size());
  const double weight = state.length.sum();
  const double eps = options.regulariser;
  Twist xi = initial_guess != nullptr
                 ? (*initial_guess) * (1.0 / speed)
                 : viscous_solve(ViscousLaw{anisotropy(law)}, state, shape_part);
  Eigen::Vector3d residual;
  Eigen::Matrix3d jacobian;
  force_balance(law, state, shape_part, xi, eps, residual, &jacobian);
  double merit = max_norm(residual) / weight;

  auto finish = [&](StopReason reason) {
    summary.reason = reason;
    summary.residual = merit;
    summary.converged = reason == StopReason::converged;
    return xi * speed;
  };

  // Newton with backtracking on ‖F‖₂.
  int iteration = 0;
  bool stalled = false;
  for (; iteration < options.max_iterations; ++iteration) {
    if (!std::isfinite(merit)) return finish(StopReason::non_finite);
    if (merit <= options.tolerance) {
      summary.iterations = iteration;
      return finish(StopReason::converged);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    if (!lu.isInvertible()) {
      stalled = true;
      break;
    }
    const Eigen::Vector3d step = -lu.solve(residual);
    const double norm0 = residual.norm();
    double alpha = 1.0;
    bool accepted = false;
    Eigen::Vector3d trial_residual;
    Eigen::Matrix3d trial_jacobian;
    for (int halving = 0; halving < 30; ++halving, alpha *= 0.5) {
      const Twist trial = xi + Twist::from_vector(alpha * step);
      force_balance(law, state, shape_part, trial, eps, trial_residual, &trial_jacobian);
      if (trial_residual.norm() <= (1.0 - 1e-4 * alpha) * norm0) {
        xi = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      stalled = true;
      break;
    }
    residual = trial_residual;
    jacobian = trial_jacobian;
    merit = max_norm(residual) / weight;
  }
  summary.iterations = iteration;
  if (!stalled) {
    return finish(merit <= options.tolerance ? StopReason::converged : StopReason::max_iterations);
  }

  // Levenberg–Marquardt on ½‖F‖² from the best point so far.
  summary.used_fallback = true;
  double lambda = 1e-3 * std::max(1.0, jacobian.norm());
  for (; iteration < 4 * options.max_iterations; ++iteration) {
    if (merit <= options.tolerance) {
      summary.iterations = iteration;
      return finish(StopReason::converged);
    }
    const Eigen::Matrix3d normal = jacobian.transpose() * jacobian;
    const Eigen::Vector3d gradient = jacobian.transpose() * residual;
    bool improved = false;
    while (lambda < 1e12) {
      const Eigen::Matrix3d damped = normal + lambda * Eigen::Matrix3d::Identity();
      const Twist trial = xi + Twist::from_vector(-damped.ldlt().solve(gradient));
      Eigen::Vector3d trial_residual;
      Eigen::Matrix3d trial_jacobian;
      force_balance(law, state, shape_part, trial, eps, trial_residual, &trial_jacobian);
      if (trial_residual.norm() < residual.norm()) {
        xi = trial;
        residual = trial_residual;
        jacobian = trial_jacobian;
        merit = max_norm(residual) / weight;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  summary.iterations = iteration;
  if (merit <= options.tolerance) return finish(StopReason::converged);
  return finish(iteration >= 4 * options.max_iterations ? StopReason::max_iterations
                                                        : StopReason::stalled);
}

}  // namespace undulate::mechanics
