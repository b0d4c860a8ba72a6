#include "undulate/mechanics/connection.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

// `stiffness` and `linearisation`, if given, receive ∂F/∂ξ and the ForceLinearisation at the
// solution.
Twist solve_at_state(const Model& model, const Eigen::VectorXd& r, const Eigen::VectorXd& r_dot,
                     MechanicsWorkspace& workspace, const Twist* initial_guess,
                     Eigen::Matrix3d* stiffness = nullptr,
                     ForceLinearisation* linearisation = nullptr,
                     const SolverOptions* options = nullptr) {
  SolverOptions solver = options != nullptr ? *options : model.solver;
  // The stiffness and linearisation are the solution's.
  if (stiffness != nullptr || linearisation != nullptr) solver.final_jacobian = true;
  SolverSummary summary;
  const Twist xi =
      solve_body_velocity(workspace.contacts, r_dot, solver, summary, initial_guess, linearisation);
  workspace.stats.add(summary);
  if (!summary.converged) {
    std::ostringstream message;
    message << "force balance did not converge at shape r = " << format_shape(r)
            << " with shape velocity " << format_shape(r_dot) << ": " << describe(summary.reason)
            << " after " << summary.iterations << " iterations (relative residual "
            << summary.residual << ")";
    throw ComputationError(message.str());
  }
  if (stiffness != nullptr) *stiffness = summary.jacobian;
  return xi;
}

// Column j of A at the shape already evaluated into workspace.state. An odd model needs only the
// forward solve, ξ(r, −e_j) = −ξ(r, e_j), whose ∂F/∂ξ and ForceLinearisation go to `stiffness`
// and `linearisation` if given.
Eigen::Vector3d connection_column(const Model& model, const Eigen::VectorXd& r, int j,
                                  MechanicsWorkspace& workspace, const Eigen::Vector3d* hint,
                                  Eigen::Matrix3d* stiffness = nullptr,
                                  ForceLinearisation* linearisation = nullptr) {
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(r.size(), j);
  const Twist guess = hint != nullptr ? Twist::from_vector(*hint) : Twist{};
  const Twist forward = solve_at_state(model, r, e, workspace, hint != nullptr ? &guess : nullptr,
                                       stiffness, linearisation);
  if (model.is_odd()) return forward.vector();
  const Twist backward_guess = -forward;
  const Twist backward = solve_at_state(model, r, -e, workspace, &backward_guess);
  return 0.5 * (forward - backward).vector();
}

Eigen::Matrix3Xd connection_at_state(const Model& model, const Eigen::VectorXd& r,
                                     MechanicsWorkspace& workspace, const Eigen::Matrix3Xd* hint) {
  auto& cached = workspace.column_solutions;
  cached.shape.resize(0);  // nothing cached matches until every column is solved
  cached.stiffness.clear();
  if (model.is_linear()) {
    SolverSummary summary;
    summary.converged = true;
    summary.reason = StopReason::linear_solve;
    workspace.stats.add(summary);
    return linear_connection(workspace.contacts);
  }
  Eigen::Matrix3Xd a(3, r.size());
  const std::size_t kept = model.is_odd() ? static_cast<std::size_t>(r.size()) : 0;
  cached.stiffness.resize(kept);
  cached.linearisation.resize(kept);
  for (int j = 0; j < r.size(); ++j) {
    const Eigen::Vector3d column_hint =
        hint != nullptr ? Eigen::Vector3d(hint->col(j)) : Eigen::Vector3d();
    const auto column = static_cast<std::size_t>(j);
    a.col(j) = connection_column(model, r, j, workspace, hint != nullptr ? &column_hint : nullptr,
                                 model.is_odd() ? &cached.stiffness[column] : nullptr,
                                 model.is_odd() ? &cached.linearisation[column] : nullptr);
  }
  cached.shape = r;
  cached.connection = a;
  return a;
}

// ∂F/∂ξ and the ForceLinearisation of the force balance for ṙ = e_j at ξ = A_j(r), j = 0, 1: from
// the last local_connection if it was this shape and connection, else evaluated into the
// workspace's cache (and the contact state left at r).
const MechanicsWorkspace::ColumnSolutions& column_state(const Model& model,
                                                        const Eigen::VectorXd& r,
                                                        const Eigen::Matrix3Xd& connection,
                                                        MechanicsWorkspace& workspace) {
  auto& cached = workspace.column_solutions;
  if (cached.stiffness.size() == 2 && cached.linearisation.size() == 2 &&
      cached.shape.size() == r.size() && cached.shape == r &&
      cached.connection.cols() == connection.cols() && cached.connection == connection) {
    return cached;
  }
  evaluate_contacts(model, r, std::nullopt, workspace);
  cached.stiffness.resize(2);
  cached.linearisation.resize(2);
  ShapeMotion motion;
  Eigen::Vector3d residual;
  for (std::size_t j = 0; j < 2; ++j) {
    shape_motion(workspace.contacts, Eigen::VectorXd::Unit(r.size(), static_cast<int>(j)), motion);
    force_balance(workspace.contacts, motion,
                  Twist::from_vector(connection.col(static_cast<int>(j))), model.solver.regulariser,
                  residual, &cached.stiffness[j], &cached.linearisation[j]);
  }
  cached.shape = r;
  cached.connection = connection;
  return cached;
}

// Whether linearised_force_balance_shape_derivative gives ∂F/∂r of this model: a body of
// segments in a frame whose second derivatives are known (a schedule's contact, which depends on
// the phase, never reaches the height function: its state cannot be evaluated without one).
bool has_exact_shape_derivative(const Model& model) {
  return model.splits_segments() && model.body.has_position_hessians();
}

// ∂A_j/∂r_axis of a smooth odd model for the columns j in `columns`, by implicit differentiation
// of F(ξ, r) = 0 at ξ = A_j(r): dξ/dr = −(∂F/∂ξ)⁻¹ ∂F/∂r, with ∂F/∂ξ at the solution (the
// column's stiffness) and ∂F/∂r at fixed ξ from the force balance with the segments' laws
// linearised at the solution: exact where has_exact_shape_derivative (`rates` of the state at
// r, which the workspace must hold), else the central difference across r ± h
// (linearised_force_balance), exact to O(h²) as the residual's own, the columns sharing the
// body's evaluation at r ± h.
Eigen::Matrix3Xd implicit_derivatives(const Model& model, const Eigen::VectorXd& r, int axis,
                                      std::initializer_list<int> columns,
                                      const Eigen::Matrix3Xd& connection,
                                      const MechanicsWorkspace::ColumnSolutions& solution,
                                      const ContactRates* rates, double h,
                                      MechanicsWorkspace& workspace) {
  const auto count = static_cast<int>(columns.size());
  Eigen::Matrix3Xd force_rate = Eigen::Matrix3Xd::Zero(3, count);
  if (rates != nullptr) {
    int c = 0;
    for (const int j : columns) {
      force_rate.col(c++) = linearised_force_balance_shape_derivative(
          workspace.contacts, *rates, Eigen::VectorXd::Unit(r.size(), j),
          Twist::from_vector(connection.col(j)), model.solver.regulariser,
          solution.linearisation[static_cast<std::size_t>(j)], axis);
    }
  } else {
    ShapeMotion motion;
    Eigen::Vector3d residual;
    for (int side = 0; side < 2; ++side) {
      Eigen::VectorXd shifted = r;
      shifted(axis) += side == 0 ? h : -h;
      evaluate_contacts(model, shifted, std::nullopt, workspace);
      int c = 0;
      for (const int j : columns) {
        shape_motion(workspace.contacts, Eigen::VectorXd::Unit(r.size(), j), motion);
        linearised_force_balance(workspace.contacts, motion, Twist::from_vector(connection.col(j)),
                                 model.solver.regulariser,
                                 solution.linearisation[static_cast<std::size_t>(j)], residual);
        force_rate.col(c++) += (side == 0 ? 0.5 : -0.5) / h * residual;
      }
    }
  }
  Eigen::Matrix3Xd out(3, count);
  int c = 0;
  for (const int j : columns) {
    out.col(c) =
        -solution.stiffness[static_cast<std::size_t>(j)].partialPivLu().solve(force_rate.col(c));
    ++c;
  }
  return out;
}

// ∂A_j/∂r_axis by central differences of A_j, each side solved afresh from A_j(r).
Eigen::Vector3d solved_column_derivative(const Model& model, const Eigen::VectorXd& r, int j,
                                         int axis, const Eigen::Vector3d& column, double h,
                                         MechanicsWorkspace& workspace) {
  Eigen::Vector3d sides[2];
  for (int side = 0; side < 2; ++side) {
    Eigen::VectorXd shifted = r;
    shifted(axis) += side == 0 ? h : -h;
    evaluate_contacts(model, shifted, std::nullopt, workspace);
    sides[side] =
        model.is_linear()
            ? Eigen::Vector3d(connection_at_state(model, shifted, workspace, nullptr).col(j))
            : connection_column(model, shifted, j, workspace, &column);
  }
  return (sides[0] - sides[1]) / (2.0 * h);
}

}  // namespace

Twist body_velocity(const Model& model, const Eigen::VectorXd& r, const Eigen::VectorXd& r_dot,
                    MechanicsWorkspace& workspace, const Twist* initial_guess,
                    std::optional<double> phase) {
  if (r_dot.size() != r.size() || !r_dot.allFinite()) {
    throw std::invalid_argument("the shape velocity needs " + std::to_string(r.size()) +
                                " finite coordinates, got " + std::to_string(r_dot.size()) +
                                (r_dot.allFinite() ? "" : " not all finite"));
  }
  evaluate_contacts(model, r, phase, workspace);
  return solve_at_state(model, r, r_dot, workspace, initial_guess);
}

Eigen::Matrix3Xd local_connection(const Model& model, const Eigen::VectorXd& r,
                                  MechanicsWorkspace& workspace, const Eigen::Matrix3Xd* hint,
                                  std::optional<double> phase) {
  evaluate_contacts(model, r, phase, workspace);
  Eigen::Matrix3Xd a = connection_at_state(model, r, workspace, hint);
  // The height function differentiates the phase-free state only.
  if (phase) {
    workspace.column_solutions.shape.resize(0);
    workspace.column_solutions.stiffness.clear();
  }
  return a;
}

void require_finite_connection(const Model& model, const Eigen::VectorXd& r,
                               const Eigen::Matrix3Xd& connection) {
  if (!connection.allFinite()) {
    throw ComputationError(model.name +
                           ": the connection is not finite at shape r = " + format_shape(r));
  }
}

HeightFunction height_function(const Model& model, const Eigen::Vector2d& r,
                               const Eigen::Matrix3Xd& connection_at_r,
                               const ConnectionOptions& options, MechanicsWorkspace& workspace) {
  if (connection_at_r.cols() != 2 || model.body.shape_dim() != 2) {
    throw std::invalid_argument(model.name +
                                ": the height function needs a 2-D shape space, the "
                                "model has " +
                                std::to_string(model.body.shape_dim()) +
                                " shape coordinates and the connection " +
                                std::to_string(connection_at_r.cols()) + " columns");
  }
  if (!connection_at_r.allFinite()) {
    throw std::invalid_argument(model.name + ": the height function needs a finite connection");
  }
  if (model.is_linear() && model.limbs.empty()) {
    evaluate_contacts(model, r, std::nullopt, workspace);
    return linear_height_function(workspace.contacts, connection_at_r);
  }
  HeightFunction out;
  out.bracket = bracket(Twist::from_vector(connection_at_r.col(0)),
                        Twist::from_vector(connection_at_r.col(1)))
                    .vector();
  const double h = options.derivative_step;
  // ∂A_column/∂r_axis: implicit differentiation where the force balance is smooth and odd (then
  // ∂A₁/∂r₁ too), central differences of solved columns otherwise (linear laws with legs: exact
  // linear solves).
  if (!model.is_linear() && model.is_odd() && model.is_smooth()) {
    const MechanicsWorkspace::ColumnSolutions& solution =
        column_state(model, r, connection_at_r, workspace);
    ContactRates rates;
    const bool exact = has_exact_shape_derivative(model);
    if (exact) {
      if (!holds_shape(workspace, r)) evaluate_contacts(model, r, std::nullopt, workspace);
      contact_rates(model.law, model.limbs, model.body, workspace.body, workspace.contact, rates);
    }
    const ContactRates* shape_rates = exact ? &rates : nullptr;
    out.derivative_r1 = implicit_derivatives(model, r, 0, {0, 1}, connection_at_r, solution,
                                             shape_rates, h, workspace);
    const Eigen::Matrix3Xd along_r2 = implicit_derivatives(model, r, 1, {0}, connection_at_r,
                                                           solution, shape_rates, h, workspace);
    out.exterior_derivative = out.derivative_r1.col(1) - along_r2.col(0);
  } else {
    auto derivative = [&](int column, int axis) -> Eigen::Vector3d {
      return solved_column_derivative(model, r, column, axis, connection_at_r.col(column), h,
                                      workspace);
    };
    out.exterior_derivative = derivative(1, 0) - derivative(0, 1);
  }
  out.total = out.exterior_derivative + out.bracket;
  return out;
}

HeightFunction linear_height_function(const ContactState& contacts,
                                      const Eigen::Matrix3Xd& connection_at_r) {
  HeightFunction out;
  out.exterior_derivative = linear_exterior_derivative(contacts, connection_at_r);
  out.bracket = bracket(Twist::from_vector(connection_at_r.col(0)),
                        Twist::from_vector(connection_at_r.col(1)))
                    .vector();
  out.total = out.exterior_derivative + out.bracket;
  return out;
}

double linearity_error(const Model& model, const Eigen::VectorXd& r,
                       const Eigen::Matrix3Xd& connection_at_r, const ConnectionOptions& options,
                       MechanicsWorkspace& workspace, LinearityWarmStart* warm_start) {
  if (model.is_linear() || options.linearity_directions <= 0) return 0.0;
  evaluate_contacts(model, r, std::nullopt, workspace);
  return linearity_error_at_state(model, r, connection_at_r, options, workspace, warm_start);
}

double linearity_error_at_state(const Model& model, const Eigen::VectorXd& r,
                                const Eigen::Matrix3Xd& connection_at_r,
                                const ConnectionOptions& options, MechanicsWorkspace& workspace,
                                LinearityWarmStart* warm_start) {
  if (model.is_linear() || options.linearity_directions <= 0) return 0.0;
  if (r.size() != 2 || connection_at_r.cols() != 2) {
    throw std::invalid_argument(model.name +
                                ": the linearity diagnostic needs a 2-D shape space, "
                                "got a shape with " +
                                std::to_string(r.size()) + " coordinates");
  }
  if (!holds_shape(workspace, r)) {
    throw std::invalid_argument(model.name +
                                ": linearity_error_at_state needs the contact state of shape r "
                                "in the workspace (local_connection at r leaves it); it holds "
                                "another shape's");
  }
  // The diagnostic reports relative differences of ξ (≳ 1e-4 where it matters); solving the
  // directions to a residual of 1e-8 of the weight leaves ξ's own error far below them, and
  // they need no Jacobian at the solution. Their solves stay out of the solver statistics, which
  // describe the connection's.
  SolverOptions solver = model.solver;
  solver.tolerance = std::max(solver.tolerance, 1e-8);
  solver.final_jacobian = false;
  const SolverStats connection_stats = workspace.stats;
  double worst = 0.0;
  // An odd model's error at −u equals its error at u.
  const int n = options.linearity_directions;
  const int distinct = model.is_odd() && n % 2 == 0 ? n / 2 : n;
  // The extrapolating polynomial's weights on the last 1…4 deviations.
  static constexpr double weights[4][4] = {{1}, {2, -1}, {3, -3, 1}, {4, -6, 4, -1}};
  std::size_t history = 0;
  if (warm_start != nullptr) {
    // Only the last kKept are used (a caller may have left more).
    const std::size_t kept = std::min(warm_start->deviations.size(), LinearityWarmStart::kKept);
    while (history < kept && warm_start->deviations[history].cols() == distinct) {
      ++history;
    }
  }
  Eigen::Matrix3Xd deviations(3, distinct);
  for (int k = 0; k < distinct; ++k) {
    // Directions between the axes, where superposition of the columns is actually tested.
    const double angle = (k + 0.5) * 2.0 * std::numbers::pi / n;
    const Eigen::VectorXd u = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Eigen::Vector3d linear = connection_at_r * u;
    Eigen::Vector3d guess = linear;
    for (std::size_t i = 0; i < history; ++i) {
      guess += weights[history - 1][i] * warm_start->deviations[i].col(k);
    }
    const Twist start = Twist::from_vector(guess);
    const Eigen::Vector3d xi =
        solve_at_state(model, r, u, workspace, &start, nullptr, nullptr, &solver).vector();
    deviations.col(k) = xi - linear;
    const double norm = xi.norm();
    if (norm > 0.0) worst = std::max(worst, deviations.col(k).norm() / norm);
  }
  workspace.stats = connection_stats;
  if (warm_start != nullptr) {
    auto& kept = warm_start->deviations;
    kept.resize(std::min(history + 1, LinearityWarmStart::kKept));
    std::move_backward(kept.begin(), kept.end() - 1, kept.end());
    kept.front() = deviations;
  }
  return worst;
}

}  // namespace undulate::mechanics
