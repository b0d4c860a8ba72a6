#include "undulate/mechanics/solver.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_models.hpp"

namespace undulate::mechanics {
namespace {

using testing::preset;

// The trunk alone, each point weighing its length (`model` must outlive the result).
ContactState state_at(const Model& model, const Eigen::VectorXd& r) {
  BodyState body;
  model.body.evaluate(r, body);
  return single_group(model.law, body);
}

ShapeMotion motion_of(const ContactState& state, const Eigen::VectorXd& r_dot) {
  ShapeMotion motion;
  shape_motion(state, r_dot, motion);
  return motion;
}

// ∂F/∂ξ against central differences of F at a fixed shape velocity.
void expect_jacobian_matches_finite_differences(const ContactState& state,
                                                const std::string& name) {
  const ShapeMotion shape_part = motion_of(state, Eigen::Vector2d(0.6, 0.8));
  const Twist xi{0.05, -0.02, 0.3};
  Eigen::Vector3d f;
  Eigen::Matrix3d j;
  force_balance(state, shape_part, xi, 1e-2, f, &j);
  const double h = 1e-7;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(c) = h;
    Eigen::Vector3d fp, fm;
    force_balance(state, shape_part, xi + Twist::from_vector(d), 1e-2, fp, nullptr);
    force_balance(state, shape_part, xi - Twist::from_vector(d), 1e-2, fm, nullptr);
    EXPECT_NEAR((j.col(c) - (fp - fm) / (2 * h)).norm(), 0.0, 1e-5) << name;
  }
}

TEST(Solver, ForceBalanceJacobianMatchesFiniteDifferences) {
  for (const char* name : {"serpenoid-coulomb", "serpenoid-granular"}) {
    const Model model = preset(name);
    expect_jacobian_matches_finite_differences(state_at(model, Eigen::Vector2d(3.0, -2.0)), name);
  }
}

TEST(Solver, ExactSegmentJacobianMatchesFiniteDifferences) {
  // The segment integrals' derivatives chained to ξ (docs/mechanics.md "Quadrature of the trunk").
  for (const char* name : {"serpenoid-coulomb", "serpenoid-granular"}) {
    const Model model = preset(name);
    BodyState body;
    model.body.evaluate(Eigen::Vector2d(3.0, -2.0), body, {}, true);
    const ContactState state = single_group(model.law, body);
    ASSERT_TRUE(state.groups[0].is_segments());
    expect_jacobian_matches_finite_differences(state, name);
  }
}

TEST(Solver, NonlinearSolveBalancesForcesAndIsHomogeneous) {
  for (const char* name : {"serpenoid-coulomb", "serpenoid-granular"}) {
    const Model model = preset(name);
    const ContactState state = state_at(model, Eigen::Vector2d(4.0, 1.0));
    const Eigen::Vector2d r_dot(-0.3, 0.9);
    SolverSummary summary;
    const Twist xi = solve_body_velocity(state, r_dot, model.solver, summary);
    ASSERT_TRUE(summary.converged) << describe(summary.reason);
    EXPECT_LE(summary.residual, model.solver.tolerance);
    EXPECT_LT(summary.iterations, 30);
    const Twist doubled = solve_body_velocity(state, 2.0 * r_dot, model.solver, summary);
    EXPECT_NEAR((doubled.vector() - 2.0 * xi.vector()).norm(), 0.0, 1e-10);
    // The residual, recomputed independently at the unit direction, vanishes.
    const ShapeMotion shape_part = motion_of(state, r_dot / r_dot.norm());
    Eigen::Vector3d f;
    force_balance(state, shape_part, xi * (1.0 / r_dot.norm()), model.solver.regulariser, f,
                  nullptr);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Solver, StepsConfirmedByTheirResidualAloneLandOnTheSameSolution) {
  // Without final_jacobian steps are confirmed by their residual alone, chord steps reuse the
  // Jacobian in hand: from a cold start and from one near the solution (the diagnostic's warm
  // start), the result is the same solution to the tolerance, the residual it reports is the one
  // there, and the Jacobian is marked as not the solution's (zero).
  for (const char* name : {"serpenoid-coulomb", "serpenoid-granular"}) {
    const Model model = preset(name);
    const ContactState state = state_at(model, Eigen::Vector2d(4.0, 1.0));
    const Eigen::Vector2d r_dot(-0.3, 0.9);
    SolverOptions options = model.solver;
    SolverSummary full, confirmed, warm;
    const Twist xi = solve_body_velocity(state, r_dot, options, full);
    options.tolerance = 1e-8;  // the linearity diagnostic's
    options.final_jacobian = false;
    const Twist same = solve_body_velocity(state, r_dot, options, confirmed);
    const Twist near_start = xi * (1.0 + 1e-3);
    const Twist from_near = solve_body_velocity(state, r_dot, options, warm, &near_start);
    for (const auto& [solution, summary] :
         {std::pair{same, confirmed}, std::pair{from_near, warm}}) {
      ASSERT_TRUE(summary.converged) << describe(summary.reason);
      EXPECT_LE(summary.residual, options.tolerance);
      EXPECT_LT((solution.vector() - xi.vector()).norm(), 1e-6 * xi.vector().norm()) << name;
    }
    EXPECT_TRUE(confirmed.jacobian.isZero() && warm.jacobian.isZero())
        << name << ": the last step was not confirmed";
    EXPECT_FALSE(full.jacobian.isZero());
    const ShapeMotion shape_part = motion_of(state, r_dot / r_dot.norm());
    Eigen::Vector3d f;
    force_balance(state, shape_part, same * (1.0 / r_dot.norm()), model.solver.regulariser, f,
                  nullptr);
    EXPECT_NEAR(f.cwiseAbs().maxCoeff() / state.total_weight(), confirmed.residual, 1e-15);
  }
}

TEST(Solver, ALinearisationOfAnotherBodyOrWithoutItsJacobianIsRefused) {
  const Model model = preset("serpenoid-granular", {"body.contact_quadrature=\"split-segments\""});
  MechanicsWorkspace ws;
  evaluate_contacts(model, Eigen::Vector2d(4.0, 1.0), std::nullopt, ws);
  const ContactState& state = ws.contacts;
  const ShapeMotion motion = motion_of(state, Eigen::Vector2d(1.0, 0.0));
  Eigen::Vector3d f;
  Eigen::Matrix3d k;
  ForceLinearisation recorded;
  EXPECT_THROW(force_balance(state, motion, Twist{}, 1e-3, f, nullptr, &recorded),
               std::invalid_argument);
  EXPECT_THROW(linearised_force_balance(state, motion, Twist{}, 1e-3, recorded, f),
               std::invalid_argument);
  force_balance(state, motion, Twist{}, 1e-3, f, &k, &recorded);
  ASSERT_FALSE(recorded.groups.front().moments.empty());
  recorded.groups.front().moments.pop_back();
  recorded.groups.front().wrench_jacobian.pop_back();
  EXPECT_THROW(linearised_force_balance(state, motion, Twist{}, 1e-3, recorded, f),
               std::invalid_argument);
}

ContactRates rates_at(const Model& model, const MechanicsWorkspace& ws) {
  ContactRates rates;
  contact_rates(model.law, model.limbs, model.body, ws.body, ws.contact, rates);
  return rates;
}

// linearised_force_balance_shape_derivative against central differences of
// linearised_force_balance across r ± h e_i, the segments' laws recorded at r.
void expect_shape_derivative_matches_finite_differences(const Model& model,
                                                        const Eigen::Vector2d& r) {
  MechanicsWorkspace ws;
  evaluate_contacts(model, r, std::nullopt, ws);
  const ContactRates rates = rates_at(model, ws);
  const Eigen::Vector2d r_dot(0.6, -0.8);
  const Twist xi{0.05, -0.02, 0.3};
  const double eps = model.solver.regulariser;
  Eigen::Vector3d f;
  Eigen::Matrix3d k;
  ForceLinearisation recorded;
  force_balance(ws.contacts, motion_of(ws.contacts, r_dot), xi, eps, f, &k, &recorded);
  Eigen::Matrix<double, 3, 2> exact;
  for (int i = 0; i < 2; ++i) {
    exact.col(i) =
        linearised_force_balance_shape_derivative(ws.contacts, rates, r_dot, xi, eps, recorded, i);
  }
  const double h = 1e-5;
  Eigen::Matrix<double, 3, 2> fd;
  MechanicsWorkspace shifted;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d sides[2];
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector2d rs = r;
      rs(i) += side == 0 ? h : -h;
      evaluate_contacts(model, rs, std::nullopt, shifted);
      linearised_force_balance(shifted.contacts, motion_of(shifted.contacts, r_dot), xi, eps,
                               recorded, sides[side]);
    }
    fd.col(i) = (sides[0] - sides[1]) / (2 * h);
  }
  const double scale = fd.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 1e-3);
  EXPECT_LT((exact - fd).cwiseAbs().maxCoeff(), 1e-7 * scale) << model.name << "\nexact\n"
                                                              << exact << "\nfinite differences\n"
                                                              << fd;
}

TEST(Solver, ShapeDerivativeOfTheLinearisedBalanceMatchesFiniteDifferences) {
  const std::vector<std::string> split = {"body.contact_quadrature=\"split-segments\""};
  // A backbone (nodes bisecting their segments) in two frames, a link chain, and legs (lizard
  // shapes where feet are switching; the robot's half-plane rule).
  expect_shape_derivative_matches_finite_differences(preset("serpenoid-granular", split),
                                                     Eigen::Vector2d(4.0, 1.0));
  expect_shape_derivative_matches_finite_differences(preset("serpenoid-granular", split),
                                                     Eigen::Vector2d(-6.5, 3.0));
  std::vector<std::string> material = split;
  material.emplace_back("body.frame=\"material-point\"");
  material.emplace_back("body.frame_s=0.3");
  expect_shape_derivative_matches_finite_differences(preset("serpenoid-coulomb", material),
                                                     Eigen::Vector2d(2.5, -5.0));
  std::vector<std::string> chain = split;
  chain.emplace_back("substrate.law=\"granular\"");
  expect_shape_derivative_matches_finite_differences(preset("purcell-viscous", chain),
                                                     Eigen::Vector2d(0.7, -1.1));
  for (const Eigen::Vector2d& r : {Eigen::Vector2d(0.4, 0.3), Eigen::Vector2d(-3.0, 5.0)}) {
    expect_shape_derivative_matches_finite_differences(preset("lizard-kadwa", split), r);
  }
  // The presets' legs come in left-right pairs, whose c sum to 1, so their total never moves:
  // one leg (Σc < 1, the trunk's share moving with it), and three (Σc > 1, moving).
  Model one_leg = preset("lizard-kadwa", split);
  one_leg.limbs.legs.resize(1);
  Model three_legs = preset("lizard-kadwa", split);
  three_legs.limbs.legs.resize(3);
  for (const Model* model : {&one_leg, &three_legs}) {
    MechanicsWorkspace ws;
    evaluate_contacts(*model, Eigen::Vector2d(0.4, 0.3), std::nullopt, ws);
    const double total = ws.contact.sum();
    EXPECT_TRUE(model == &one_leg ? total < 1.0 : total > 1.0) << total;
    expect_shape_derivative_matches_finite_differences(*model, Eigen::Vector2d(0.4, 0.3));
  }
  expect_shape_derivative_matches_finite_differences(preset("robot-belly", split),
                                                     Eigen::Vector2d(0.2, -0.1));
}

TEST(Solver, ShapeDerivativeOfTheLinearisedBalanceRefusesMismatches) {
  const Model model = preset("lizard-kadwa", {"body.contact_quadrature=\"split-segments\""});
  MechanicsWorkspace ws;
  evaluate_contacts(model, Eigen::Vector2d(0.4, 0.3), std::nullopt, ws);
  const ContactRates rates = rates_at(model, ws);
  Eigen::Vector3d f;
  Eigen::Matrix3d k;
  ForceLinearisation recorded;
  const Eigen::Vector2d r_dot(1.0, 0.0);
  force_balance(ws.contacts, motion_of(ws.contacts, r_dot), Twist{}, 1e-3, f, &k, &recorded);
  auto derivative = [&](const ContactRates& with, const ForceLinearisation& of, int axis) {
    return linearised_force_balance_shape_derivative(ws.contacts, with, r_dot, Twist{}, 1e-3, of,
                                                     axis);
  };
  EXPECT_NO_THROW(derivative(rates, recorded, 1));
  EXPECT_THROW(derivative(rates, recorded, 2), std::invalid_argument);
  EXPECT_THROW(derivative(ContactRates{}, recorded, 0), std::invalid_argument);
  ContactRates fewer = rates;
  fewer.position_hessian[1] = rates.position_hessian[1].topRows(2);
  EXPECT_THROW(derivative(fewer, recorded, 0), std::invalid_argument);
  ForceLinearisation shorter = recorded;
  shorter.groups.front().moments.pop_back();
  EXPECT_THROW(derivative(rates, shorter, 0), std::invalid_argument);
  // A schedule's contact depends on the gait's phase, not on the shape.
  const Model scheduled = preset(
      "lizard-kadwa", {"limbs.contact=\"schedule\"", "body.contact_quadrature=\"split-segments\""});
  ContactRates none;
  EXPECT_THROW(
      contact_rates(scheduled.law, scheduled.limbs, scheduled.body, ws.body, ws.contact, none),
      std::invalid_argument);
  Limbs stray = model.limbs;
  stray.legs.front().girdle = 7;
  EXPECT_THROW(contact_rates(model.law, stray, model.body, ws.body, ws.contact, none),
               std::invalid_argument);
  const Eigen::VectorXd two_legs = ws.contact.head(2);
  EXPECT_THROW(contact_rates(model.law, model.limbs, model.body, ws.body, two_legs, none),
               std::invalid_argument);
}

TEST(Solver, ReportsAFailureInsteadOfReturningSilently) {
  const Model model = preset("serpenoid-granular", {"solver.max_iterations=1"});
  const ContactState state = state_at(model, Eigen::Vector2d(6.0, -5.0));
  SolverSummary summary;
  solve_body_velocity(state, Eigen::Vector2d(1.0, 0.0), model.solver, summary);
  EXPECT_FALSE(summary.converged);
  EXPECT_GT(summary.residual, model.solver.tolerance);
}

TEST(Solver, ViscousSolveEqualsTheLinearConnection) {
  const Model model = preset("serpenoid-viscous");
  const ContactState state = state_at(model, Eigen::Vector2d(2.0, 5.0));
  const Eigen::Vector2d r_dot(0.7, -0.4);
  SolverSummary summary;
  const Twist xi = solve_body_velocity(state, r_dot, model.solver, summary);
  EXPECT_EQ(summary.reason, StopReason::linear_solve);
  const Eigen::Vector3d via_connection = linear_connection(state) * r_dot;
  EXPECT_NEAR((xi.vector() - via_connection).norm(), 0.0, 1e-14);
}

TEST(Solver, ZeroShapeVelocityGivesZeroTwist) {
  const Model model = preset("serpenoid-granular");
  const ContactState state = state_at(model, Eigen::Vector2d(1.0, 1.0));
  SolverSummary summary;
  const Twist xi = solve_body_velocity(state, Eigen::Vector2d::Zero(), model.solver, summary);
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(xi.vector().norm(), 0.0);
}

}  // namespace
}  // namespace undulate::mechanics
