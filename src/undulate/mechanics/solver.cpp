#include "undulate/mechanics/solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/detail/vector_copies.hpp"

namespace undulate::mechanics {
namespace {

double max_norm(const Eigen::Vector3d& v) {
  return v.cwiseAbs().maxCoeff();
}

// J v, J the quarter turn.
Eigen::Vector2d quarter_turn(const Eigen::Vector2d& v) {
  return {-v.y(), v.x()};
}
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// G_q = [[1, 0, −p_y], [0, 1, p_x]]: element velocity per unit body twist.
Eigen::Matrix<double, 2, 3> twist_to_point(const Eigen::Vector2d& p) {
  Eigen::Matrix<double, 2, 3> g;
  g << 1.0, 0.0, -p.y(), 0.0, 1.0, p.x();
  return g;
}

// K += Gᵀ W G at point p, written out: G = [I | J p], so Gᵀ W G = [[W, W J p], [(J p)ᵀ W,
// (J p)ᵀ W J p]] with J p = (−p_y, p_x).
void add_point_stiffness(const Eigen::Matrix2d& w, const Eigen::Vector2d& p, Eigen::Matrix3d& k) {
  const Eigen::Vector2d jp = quarter_turn(p);
  const Eigen::Vector2d turn = w * jp;
  k.topLeftCorner<2, 2>() += w;
  k.topRightCorner<2, 1>() += turn;
  k.block<1, 2>(2, 0) += jp.transpose() * w;
  k(2, 2) += jp.dot(turn);
}

// Gᵀ f = (f, (J p) · f): the wrench of force f at point p.
Eigen::Vector3d point_wrench(const Eigen::Vector2d& f, const Eigen::Vector2d& p) {
  return {f.x(), f.y(), cross(p, f)};
}

// (a₀, a₁, b₀, b₁) of each segment of a group at twist ξ (the interval [−L/2, L/2] behind its
// centre).
[[gnu::always_inline]] inline void segment_velocities(const ContactGroup& group,
                                                      const GroupMotion& motion, const Twist& xi,
                                                      SegmentVelocity* velocities) {
  const Eigen::Vector3d twist = xi.vector();
  for (int q = 0; q < group.size(); ++q) {
    const SegmentMaps& maps = group.segment_maps[static_cast<std::size_t>(q)];
    const Eigen::Vector4d a = maps.from_twist * twist + motion.segment_offset.col(q);
    const double half = 0.5 * group.segment_length(q);
    velocities[q] = {a(0), a(1), a(2), a(3), -half, half};
  }
}

// The segments' wrenches T_q f_q into the residual and, with `law_jacobians`, T_q L_q ∂a_q/∂ξ
// into the Jacobian (and T_q L_q, f_q into the linearisation, sized by the caller, if given).
[[gnu::always_inline]] inline void add_segment_wrenches(const ContactGroup& group,
                                                        const SegmentForce* forces,
                                                        const SegmentForceJacobian* law_jacobians,
                                                        Eigen::Vector3d* residual,
                                                        Eigen::Matrix3d* jacobian,
                                                        ForceLinearisation::Group* linearisation) {
  for (int q = 0; q < group.size(); ++q) {
    const SegmentMaps& maps = group.segment_maps[static_cast<std::size_t>(q)];
    const SegmentForce& f = forces[q];
    residual->noalias() += maps.to_wrench * f;
    if (jacobian == nullptr) continue;
    const Eigen::Matrix<double, 3, 4> wrench_jacobian = maps.to_wrench * law_jacobians[q];
    jacobian->noalias() += wrench_jacobian * maps.from_twist;
    if (linearisation != nullptr) {
      linearisation->moments[static_cast<std::size_t>(q)] = f;
      linearisation->wrench_jacobian[static_cast<std::size_t>(q)] = wrench_jacobian;
    }
  }
}

template <class Law>
void accumulate_segments(const Law& law, const ContactGroup& group, const GroupMotion& motion,
                         const Twist& xi, double epsilon, Eigen::Vector3d& residual,
                         Eigen::Matrix3d* jacobian, ForceLinearisation::Group* linearisation) {
  const auto n = static_cast<std::size_t>(group.size());
  // The group's intervals, then the law on all of them at once (it may vectorise across them).
  thread_local std::vector<SegmentVelocity> velocities;
  thread_local std::vector<SegmentForce> forces;
  thread_local std::vector<SegmentForceJacobian> law_jacobians;
  velocities.resize(n);
  forces.resize(n);
  if (jacobian != nullptr) law_jacobians.resize(n);
  const VectorIsa isa = vector_isa();
  detail::run_on<&segment_velocities>(isa, group, motion, xi, velocities.data());
  law.segment_forces(velocities.data(), group.size(), epsilon, forces.data(),
                     jacobian != nullptr ? law_jacobians.data() : nullptr);
  if (linearisation != nullptr) {
    linearisation->moments.resize(n);
    linearisation->wrench_jacobian.resize(n);
  }
  detail::run_on<&add_segment_wrenches>(isa, group, forces.data(), law_jacobians.data(), &residual,
                                        jacobian, linearisation);
}

template <class Law>
void accumulate(const Law& law, const ContactGroup& group, const GroupMotion& group_motion,
                const Twist& xi, double epsilon, Eigen::Vector3d& residual,
                Eigen::Matrix3d* jacobian, ForceLinearisation::Group* linearisation = nullptr) {
  if constexpr (!Law::is_linear()) {
    if (group.is_segments()) {
      accumulate_segments(law, group, group_motion, xi, epsilon, residual, jacobian, linearisation);
      return;
    }
  }
  if (linearisation != nullptr) {
    linearisation->moments.clear();
    linearisation->wrench_jacobian.clear();
  }
  UNDULATE_ASSERT(!group.is_segments(), "a linear law integrates exactly at the Gauss points");
  const Eigen::Matrix2Xd& motion = group_motion.linear;
  for (int q = 0; q < group.size(); ++q) {
    const Eigen::Vector2d p = group.position.col(q);
    const Eigen::Vector2d v(xi.x - xi.theta * p.y() + motion(0, q),
                            xi.y + xi.theta * p.x() + motion(1, q));
    const ElementForce f = law.evaluate(v, group.tangent.col(q), group.weight(q), epsilon);
    residual += point_wrench(f.force, p);
    if (jacobian != nullptr) add_point_stiffness(f.jacobian, p, *jacobian);
  }
}

// K = ∂F/∂ξ and C = ∂F/∂ṙ of the laws' linear drags (exact for linear laws, a starting guess
// for the others); `motion`, if given, replaces C by C ṙ.
void linear_balance(const ContactState& contacts, const ShapeMotion* motion,
                    Eigen::Matrix3d& stiffness, Eigen::Matrix3Xd& coupling) {
  stiffness.setZero();
  const auto m = contacts.groups.front().position_jacobian.cols();
  coupling = Eigen::Matrix3Xd::Zero(3, motion != nullptr ? 1 : m);
  for (std::size_t k = 0; k < contacts.groups.size(); ++k) {
    const ContactGroup& group = contacts.groups[k];
    std::visit(
        [&](const auto& law) {
          for (int q = 0; q < group.size(); ++q) {
            const Eigen::Vector2d p = group.position.col(q);
            const Eigen::Matrix2d w = group.weight(q) * law.linear_drag(group.tangent.col(q));
            add_point_stiffness(w, p, stiffness);
            // C += Gᵀ W ∂p/∂r (or Gᵀ W ∂p/∂r ṙ), Gᵀ W = [W; (J p)ᵀ W].
            const Eigen::RowVector2d turn = Eigen::RowVector2d(-p.y(), p.x()) * w;
            if (motion != nullptr) {
              const Eigen::Vector2d v = (*motion)[k].linear.col(q);
              coupling.col(0).head<2>().noalias() += w * v;
              coupling(2, 0) += turn.dot(v);
            } else {
              const auto dp = group.position_jacobian.middleRows(2 * q, 2);
              coupling.topRows<2>().noalias() += w * dp;
              coupling.row(2).noalias() += turn * dp;
            }
          }
        },
        *group.law);
  }
}

// ξ = −K⁻¹ C ṙ with the laws' linear drags.
Twist linear_solve(const ContactState& contacts, const ShapeMotion& motion) {
  Eigen::Matrix3d stiffness;
  Eigen::Matrix3Xd coupling;
  linear_balance(contacts, &motion, stiffness, coupling);
  return Twist::from_vector(-stiffness.partialPivLu().solve(coupling.col(0)));
}

// Newton with backtracking on ‖F‖₂ at regulariser `eps`, then Levenberg–Marquardt if Newton
// stalls; for a unit shape velocity. `linearisation`, if given, is kept at the current iterate
// (each accepted trial's), so it ends at the solution.
Twist newton_solve(const ContactState& contacts, const ShapeMotion& motion, const Twist& start,
                   double eps, const SolverOptions& options, SolverSummary& summary,
                   ForceLinearisation* linearisation) {
  UNDULATE_ASSERT(linearisation == nullptr || options.final_jacobian,
                  "the linearisation at the solution needs its Jacobian");
  summary = SolverSummary{};
  const double weight = contacts.total_weight();
  Twist xi = start;
  Eigen::Vector3d residual;
  Eigen::Matrix3d jacobian;
  // Trials record into a buffer of this thread's that keeps its capacity from solve to solve.
  thread_local ForceLinearisation trial_linearisation;
  ForceLinearisation* const trial_record =
      linearisation != nullptr ? &trial_linearisation : nullptr;
  auto accept_linearisation = [&] {
    if (linearisation != nullptr) std::swap(*linearisation, trial_linearisation);
  };
  force_balance(contacts, motion, xi, eps, residual, &jacobian, linearisation);
  double merit = max_norm(residual) / weight;

  // Whether `jacobian` is ∂F/∂ξ at xi (else at an earlier iterate: a chord step's).
  bool current = true;
  auto finish = [&](StopReason reason) {
    summary.reason = reason;
    summary.residual = merit;
    summary.converged = reason == StopReason::converged;
    summary.jacobian = current ? jacobian : Eigen::Matrix3d::Zero();
    return xi;
  };
  auto refresh_jacobian = [&] {
    force_balance(contacts, motion, xi, eps, residual, &jacobian, linearisation);
    current = true;
  };

  // Newton with backtracking on ‖F‖₂. Where the solution's Jacobian is not needed, each full step
  // with the Jacobian in hand is first confirmed by its residual alone, and taken if it converges
  // or cuts the residual tenfold; the next step then reuses that Jacobian (a chord step: its
  // error is O(the distance the iterates moved), so near the solution the steps contract about as
  // Newton's do), and the Jacobian is evaluated afresh only when a step stops contracting.
  int iteration = 0;
  bool stalled = false;
  for (; iteration < options.max_iterations; ++iteration) {
    if (!std::isfinite(merit)) return finish(StopReason::non_finite);
    if (merit <= options.tolerance) {
      summary.iterations = iteration;
      return finish(StopReason::converged);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    // A chord step's Jacobian was factorised, and found invertible, at the step before.
    if (!lu.isInvertible()) {
      stalled = true;
      break;
    }
    const Eigen::Vector3d step = -lu.solve(residual);
    const double norm0 = residual.norm();
    Eigen::Vector3d trial_residual;
    if (!options.final_jacobian) {
      const Twist trial = xi + Twist::from_vector(step);
      force_balance(contacts, motion, trial, eps, trial_residual, nullptr);
      const double trial_merit = max_norm(trial_residual) / weight;
      if (trial_residual.norm() <= (1.0 - 1e-4) * norm0 &&
          (trial_merit <= options.tolerance || trial_merit <= 0.1 * merit)) {
        xi = trial;
        residual = trial_residual;
        merit = trial_merit;
        current = false;
        continue;
      }
      if (!current) {
        refresh_jacobian();
        continue;
      }
    }
    double alpha = 1.0;
    bool accepted = false;
    Eigen::Matrix3d trial_jacobian;
    for (int halving = 0; halving < 30; ++halving, alpha *= 0.5) {
      const Twist trial = xi + Twist::from_vector(alpha * step);
      force_balance(contacts, motion, trial, eps, trial_residual, &trial_jacobian, trial_record);
      if (trial_residual.norm() <= (1.0 - 1e-4 * alpha) * norm0) {
        xi = trial;
        accept_linearisation();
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
      force_balance(contacts, motion, trial, eps, trial_residual, &trial_jacobian, trial_record);
      if (trial_residual.norm() < residual.norm()) {
        xi = trial;
        accept_linearisation();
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

void shape_motion(const ContactState& contacts, const Eigen::VectorXd& shape_velocity,
                  ShapeMotion& motion) {
  motion.resize(contacts.groups.size());
  for (std::size_t k = 0; k < contacts.groups.size(); ++k) {
    const ContactGroup& group = contacts.groups[k];
    // Written out, into the kept arrays: as products of these dynamic matrices they call Eigen's
    // general matrix-vector kernel and allocate their results.
    const Eigen::Index m = shape_velocity.size();
    motion[k].linear.resize(2, group.size());
    for (int q = 0; q < group.size(); ++q) {
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      for (Eigen::Index j = 0; j < m; ++j) {
        v += shape_velocity(j) * group.position_jacobian.block<2, 1>(2 * q, j);
      }
      motion[k].linear.col(q) = v;
    }
    if (!group.is_segments() || is_linear(*group.law)) {
      motion[k].segment_offset.resize(4, 0);
      continue;
    }
    motion[k].angular.resize(group.size());
    for (int q = 0; q < group.size(); ++q) {
      motion[k].angular(q) = group.heading_jacobian.row(q).dot(shape_velocity);
    }
    motion[k].segment_offset.resize(4, group.size());
    for (int q = 0; q < group.size(); ++q) {
      motion[k].segment_offset.col(q) =
          group.segment_maps[static_cast<std::size_t>(q)].from_centre *
          Eigen::Vector3d(motion[k].linear(0, q), motion[k].linear(1, q), motion[k].angular(q));
    }
  }
}

void force_balance(const ContactState& contacts, const ShapeMotion& motion, const Twist& xi,
                   double epsilon, Eigen::Vector3d& residual, Eigen::Matrix3d* jacobian,
                   ForceLinearisation* linearisation) {
  if (linearisation != nullptr && jacobian == nullptr) {
    throw std::invalid_argument(
        "force_balance: a force linearisation is recorded with the "
        "Jacobian, and none was asked for");
  }
  residual.setZero();
  if (jacobian != nullptr) jacobian->setZero();
  if (linearisation != nullptr) linearisation->groups.resize(contacts.groups.size());
  for (std::size_t k = 0; k < contacts.groups.size(); ++k) {
    const ContactGroup& group = contacts.groups[k];
    std::visit(
        [&](const auto& law) {
          accumulate(law, group, motion[k], xi, epsilon, residual, jacobian,
                     linearisation != nullptr ? &linearisation->groups[k] : nullptr);
        },
        *group.law);
  }
}

void linearised_force_balance(const ContactState& contacts, const ShapeMotion& motion,
                              const Twist& xi, double epsilon,
                              const ForceLinearisation& linearisation, Eigen::Vector3d& residual) {
  const auto other_body = [] {
    return std::invalid_argument(
        "linearised_force_balance: the linearisation was recorded on another body (or none was "
        "recorded: linear laws and a zero shape velocity record none)");
  };
  if (linearisation.groups.size() != contacts.groups.size()) throw other_body();
  residual.setZero();
  const Eigen::Vector3d twist = xi.vector();
  for (std::size_t k = 0; k < contacts.groups.size(); ++k) {
    const ContactGroup& group = contacts.groups[k];
    const ForceLinearisation::Group& recorded = linearisation.groups[k];
    if (recorded.moments.empty()) {
      std::visit(
          [&](const auto& law) {
            accumulate(law, group, motion[k], xi, epsilon, residual, nullptr);
          },
          *group.law);
      continue;
    }
    if (recorded.moments.size() != group.segment_maps.size()) throw other_body();
    for (std::size_t q = 0; q < recorded.moments.size(); ++q) {
      const SegmentMaps& maps = group.segment_maps[q];
      const Eigen::Vector4d a =
          maps.from_twist * twist + motion[k].segment_offset.col(static_cast<Eigen::Index>(q));
      residual.noalias() += maps.to_wrench * recorded.moments[q] + recorded.wrench_jacobian[q] * a;
    }
  }
}

namespace {

// The velocity v = G(p) ξ + ∂p/∂r ṙ of point q of a group and ∂v/∂r_axis at fixed ξ, ṙ.
[[gnu::always_inline]] inline void point_velocity(const ContactGroup& group,
                                                  const Eigen::MatrixXd& hessian, int q,
                                                  const Eigen::VectorXd& shape_velocity,
                                                  const Twist& xi, int axis, Eigen::Vector2d& v,
                                                  Eigen::Vector2d& dv) {
  const auto m = shape_velocity.size();
  const Eigen::Vector2d p = group.position.col(q);
  // Written out: a dynamic-size product of these 2 × m blocks calls Eigen's general kernel.
  v = Eigen::Vector2d(xi.x - p.y() * xi.theta, xi.y + p.x() * xi.theta);
  dv = xi.theta * quarter_turn(group.position_jacobian.block<2, 1>(2 * q, axis));
  for (Eigen::Index j = 0; j < m; ++j) {
    v += shape_velocity(j) * group.position_jacobian.block<2, 1>(2 * q, j);
    dv += shape_velocity(j) * hessian.block<2, 1>(2 * q, axis * m + j);
  }
}

// Σ_q ∂/∂r_axis [T_q f_q⁰ + W_q⁰ a_q] of a group of segments (compiled for each instruction set).
[[gnu::always_inline]] inline Eigen::Vector3d segments_shape_derivative(
    const ContactGroup& group, const ForceLinearisation::Group& recorded,
    const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& weight_jacobian,
    const Eigen::VectorXd& shape_velocity, const Twist& xi, int axis) {
  const int n = group.size();
  Eigen::Vector3d derivative = Eigen::Vector3d::Zero();
  for (int q = 0; q < n; ++q) {
    const Eigen::Vector2d p = group.position.col(q);
    const Eigen::Vector2d t = group.tangent.col(q);
    const Eigen::Vector2d dp = group.position_jacobian.block<2, 1>(2 * q, axis);
    const double rate = group.heading_jacobian(q, axis);
    // The nodes' tangents turn at their angles' rates: the bisector of θ_q and θ_nb turns at the
    // mean rate, an end node's (at (3θ_q − θ_nb)/2) at (3∂θ_q − ∂θ_nb)/2.
    auto node_rate = [&](int neighbour, bool end) {
      if (!group.bisected_nodes) return rate;
      const double other = group.heading_jacobian(neighbour, axis);
      return end ? 0.5 * (3.0 * rate - other) : 0.5 * (rate + other);
    };
    const double head_rate = q == 0 ? node_rate(1, true) : node_rate(q - 1, false);
    const double tail_rate = q + 1 == n ? node_rate(q - 1, true) : node_rate(q + 1, false);
    const Eigen::Vector2d head = group.law_tangent.col(3 * q);
    const Eigen::Vector2d tail = group.law_tangent.col(3 * q + 2);
    const Eigen::Vector2d d_head = head_rate * quarter_turn(head);
    const Eigen::Vector2d d_tail = tail_rate * quarter_turn(tail);
    const double length = group.segment_length(q);

    // T f⁰ = density (F, p × F − t × M) with F = t_m f₀ + Δt f₁ + J(t_m f₃ + Δt f₄), M the same
    // on f₁, f₂, f₄, f₅ (contact.cpp, segment_maps).
    const SegmentForce& f = recorded.moments[static_cast<std::size_t>(q)];
    const Eigen::Vector2d mid = 0.5 * (head + tail), slope = (tail - head) / length;
    const Eigen::Vector2d d_mid = 0.5 * (d_head + d_tail), d_slope = (d_tail - d_head) / length;
    auto mix = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, int k) -> Eigen::Vector2d {
      return a * f(k) + b * f(k + 1) + quarter_turn(a * f(k + 3) + b * f(k + 4));
    };
    const Eigen::Vector2d force = mix(mid, slope, 0), moment = mix(mid, slope, 1);
    const Eigen::Vector2d d_force = mix(d_mid, d_slope, 0), d_moment = mix(d_mid, d_slope, 1);
    const double density = group.weight(q) / length;
    const double d_density = weight_jacobian(q, axis) / length;
    derivative.head<2>() += density * d_force + d_density * force;
    derivative.z() += density * (cross(dp, force) + cross(p, d_force) -
                                 cross(rate * quarter_turn(t), moment) - cross(t, d_moment)) +
                      d_density * (cross(p, force) - cross(t, moment));

    // W⁰ ∂a: a = (mean, slope of the nodes' α = τ·V and ζ = Jτ·V), the nodes moving at
    // V = v_c ± (L/2) ω n, v_c = G(p) ξ + ∂p/∂r ṙ, ω = ξ_θ + ∂θ/∂r ṙ, n = J t.
    Eigen::Vector2d v_centre, dv;
    point_velocity(group, hessian, q, shape_velocity, xi, axis, v_centre, dv);
    const double omega = xi.theta + group.heading_jacobian.row(q).dot(shape_velocity);
    const double half = 0.5 * length;
    const Eigen::Vector2d normal = quarter_turn(t), d_normal = -rate * t;
    const Eigen::Vector2d v_head = v_centre + half * omega * normal;
    const Eigen::Vector2d v_tail = v_centre - half * omega * normal;
    const Eigen::Vector2d dv_head = dv + half * omega * d_normal;
    const Eigen::Vector2d dv_tail = dv - half * omega * d_normal;
    const double d_alpha_head = d_head.dot(v_head) + head.dot(dv_head);
    const double d_alpha_tail = d_tail.dot(v_tail) + tail.dot(dv_tail);
    const double d_zeta_head = -head_rate * head.dot(v_head) + quarter_turn(head).dot(dv_head);
    const double d_zeta_tail = -tail_rate * tail.dot(v_tail) + quarter_turn(tail).dot(dv_tail);
    const Eigen::Vector4d d_a(
        0.5 * (d_alpha_head + d_alpha_tail), (d_alpha_tail - d_alpha_head) / length,
        0.5 * (d_zeta_head + d_zeta_tail), (d_zeta_tail - d_zeta_head) / length);
    derivative.noalias() += recorded.wrench_jacobian[static_cast<std::size_t>(q)] * d_a;
  }
  return derivative;
}

// Σ_q ∂/∂r_axis (f_q, p_q × f_q) of a group of points, f = w R(θ) g(R(−θ) v): every law turns with
// its tangent and scales with its weight, so ∂f = ∂w f₁ + w [∂f₁/∂v ∂v + (J f₁ − ∂f₁/∂v J v) ∂θ]
// with f₁ the law at unit weight.
template <class Law>
Eigen::Vector3d points_shape_derivative(const Law& law, const ContactGroup& group,
                                        const Eigen::MatrixXd& hessian,
                                        const Eigen::MatrixXd& weight_jacobian,
                                        const Eigen::VectorXd& shape_velocity, const Twist& xi,
                                        double epsilon, int axis) {
  Eigen::Vector3d derivative = Eigen::Vector3d::Zero();
  for (int q = 0; q < group.size(); ++q) {
    Eigen::Vector2d v, dv;
    point_velocity(group, hessian, q, shape_velocity, xi, axis, v, dv);
    const ElementForce unit = law.evaluate(v, group.tangent.col(q), 1.0, epsilon);
    const double w = group.weight(q);
    const Eigen::Vector2d force = w * unit.force;
    const Eigen::Vector2d d_force =
        weight_jacobian(q, axis) * unit.force +
        w * (unit.jacobian * dv + group.heading_jacobian(q, axis) *
                                      (quarter_turn(unit.force) - unit.jacobian * quarter_turn(v)));
    derivative.head<2>() += d_force;
    derivative.z() += cross(group.position_jacobian.block<2, 1>(2 * q, axis), force) +
                      cross(group.position.col(q), d_force);
  }
  return derivative;
}

}  // namespace

Eigen::Vector3d linearised_force_balance_shape_derivative(
    const ContactState& contacts, const ContactRates& rates, const Eigen::VectorXd& shape_velocity,
    const Twist& xi, double epsilon, const ForceLinearisation& linearisation, int axis) {
  const std::size_t count = contacts.groups.size();
  const auto mismatch = [](const char* what) {
    return std::invalid_argument(std::string("linearised_force_balance_shape_derivative: ") + what +
                                 " do not match this contact state");
  };
  if (linearisation.groups.size() != count) throw mismatch("the linearisation's groups");
  if (rates.position_hessian.size() != count || rates.weight_jacobian.size() != count) {
    throw mismatch("the contact rates' groups");
  }
  Eigen::Vector3d derivative = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const ContactGroup& group = contacts.groups[k];
    const auto n = static_cast<Eigen::Index>(group.size());
    const auto m = group.position_jacobian.cols();
    const Eigen::MatrixXd& hessian = rates.position_hessian[k];
    const Eigen::MatrixXd& weight_jacobian = rates.weight_jacobian[k];
    if (hessian.rows() != 2 * n || hessian.cols() != m * m || weight_jacobian.rows() != n ||
        weight_jacobian.cols() != m) {
      throw mismatch("the contact rates' sizes");
    }
    if (shape_velocity.size() != m || axis < 0 || axis >= m) {
      throw mismatch("the shape velocity or axis");
    }
    const ForceLinearisation::Group& recorded = linearisation.groups[k];
    if (recorded.moments.empty()) {
      if (group.is_segments() && n > 0) throw mismatch("the linearisation's segments");
      std::visit(
          [&](const auto& law) {
            derivative += points_shape_derivative(law, group, hessian, weight_jacobian,
                                                  shape_velocity, xi, epsilon, axis);
          },
          *group.law);
      continue;
    }
    if (recorded.moments.size() != static_cast<std::size_t>(n) ||
        recorded.wrench_jacobian.size() != static_cast<std::size_t>(n)) {
      throw mismatch("the linearisation's segments");
    }
    derivative += detail::run_on<&segments_shape_derivative>(
        vector_isa(), group, recorded, hessian, weight_jacobian, shape_velocity, xi, axis);
  }
  return derivative;
}

Eigen::Matrix3Xd linear_connection(const ContactState& contacts) {
  UNDULATE_ASSERT(contacts.is_linear(), "the exact linear connection needs linear laws");
  Eigen::Matrix3d stiffness;
  Eigen::Matrix3Xd coupling;
  linear_balance(contacts, nullptr, stiffness, coupling);
  return -stiffness.partialPivLu().solve(coupling);
}

Eigen::Vector3d linear_exterior_derivative(const ContactState& contacts,
                                           const Eigen::Matrix3Xd& connection) {
  UNDULATE_ASSERT(contacts.is_linear() && connection.cols() == 2 && contacts.groups.size() == 1,
                  "the exact exterior derivative needs a limbless body under a linear law and a "
                  "2-D shape");
  const Eigen::Vector3d a1 = connection.col(0), a2 = connection.col(1);
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();
  Eigen::Vector3d curl = Eigen::Vector3d::Zero();  // Σ ε_ij ∂_i(K A + C)_j at fixed A
  for (const ContactGroup& group : contacts.groups) {
    UNDULATE_ASSERT(group.heading_jacobian.rows() == group.size() && !group.is_segments(),
                    "the points' heading Jacobians");
    std::visit(
        [&](const auto& law) {
          for (int q = 0; q < group.size(); ++q) {
            const Eigen::Vector2d p = group.position.col(q);
            const auto g = twist_to_point(p);
            const Eigen::Matrix2d drag = group.weight(q) * law.linear_drag(group.tangent.col(q));
            const Eigen::Matrix2d dp = group.position_jacobian.middleRows(2 * q, 2);
            const Eigen::Vector2d v1 = g * a1 + dp.col(0), v2 = g * a2 + dp.col(1);
            const Eigen::Vector2d f1 = drag * v1, f2 = drag * v2;
            add_point_stiffness(drag, p, stiffness);
            // ∂_i W = ∂_iθ (J W − W J) (the law turns with the tangent); ∂_i(G A_j) = A_θj J ∂_ip;
            // ∂_i Gᵀ f = (0, 0, ∂_ip × f).
            const Eigen::Vector2d turn =
                group.heading_jacobian(q, 0) * v2 - group.heading_jacobian(q, 1) * v1;
            // J W − W J = [[−(W₀₁ + W₁₀), W₀₀ − W₁₁], [W₀₀ − W₁₁, W₀₁ + W₁₀]], J v = (−v_y, v_x).
            const double twist = drag(0, 1) + drag(1, 0), stretch = drag(0, 0) - drag(1, 1);
            const Eigen::Vector2d commutator_turn(-twist * turn.x() + stretch * turn.y(),
                                                  stretch * turn.x() + twist * turn.y());
            const Eigen::Vector2d force =
                commutator_turn + drag * quarter_turn(a2.z() * dp.col(0) - a1.z() * dp.col(1));
            curl += point_wrench(force, p);
            curl.z() += cross(dp.col(0), f2) - cross(dp.col(1), f1);
          }
        },
        *group.law);
  }
  return -stiffness.partialPivLu().solve(curl);
}

Twist solve_body_velocity(const ContactState& contacts, const Eigen::VectorXd& shape_velocity,
                          const SolverOptions& options, SolverSummary& summary,
                          const Twist* initial_guess, ForceLinearisation* at_solution) {
  summary = SolverSummary{};
  const double speed = shape_velocity.norm();
  if (at_solution != nullptr && (speed == 0.0 || contacts.is_linear())) {
    at_solution->groups.clear();  // nothing to record
  }
  if (speed == 0.0) {
    summary.converged = true;
    summary.reason = StopReason::zero_shape_velocity;
    return {};
  }
  const double weight = contacts.total_weight();
  thread_local ShapeMotion motion;  // its arrays kept from solve to solve
  if (contacts.is_linear()) {
    shape_motion(contacts, shape_velocity, motion);
    const Twist xi = linear_solve(contacts, motion);
    Eigen::Vector3d residual;
    force_balance(contacts, motion, xi, 0.0, residual, nullptr);
    summary.converged = true;
    summary.reason = StopReason::linear_solve;
    summary.residual = max_norm(residual) / (weight * speed);
    return xi;
  }

  // The linearisation at the solution is taken with the solution's Jacobian.
  SolverOptions solver = options;
  if (at_solution != nullptr) solver.final_jacobian = true;
  // Rate-independent laws are homogeneous of degree 1 in ṙ: solve for the unit direction.
  shape_motion(contacts, shape_velocity / speed, motion);
  const Twist start =
      initial_guess != nullptr ? (*initial_guess) * (1.0 / speed) : linear_solve(contacts, motion);
  Twist xi =
      newton_solve(contacts, motion, start, solver.regulariser, solver, summary, at_solution);
  if (!summary.converged && summary.reason != StopReason::non_finite) {
    // Continuation in ε: solve a smoother problem first and sharpen it step by step, each solve
    // starting from the last (near-sticking point contacts defeat Newton at the target ε).
    const int spent = summary.iterations;
    xi = linear_solve(contacts, motion);
    for (double epsilon = 0.1; epsilon > solver.regulariser; epsilon *= 0.25) {
      xi = newton_solve(contacts, motion, xi, epsilon, solver, summary, nullptr);
    }
    xi = newton_solve(contacts, motion, xi, solver.regulariser, solver, summary, at_solution);
    summary.iterations += spent;
    summary.used_fallback = true;
  }
  return xi * speed;
}

}  // namespace undulate::mechanics
