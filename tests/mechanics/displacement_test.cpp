#include "undulate/mechanics/displacement.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_models.hpp"

namespace undulate::mechanics {
namespace {

using testing::parse_gait;
using testing::preset;

GaitDisplacement run(const Model& model, const std::string& spec, int steps = 400) {
  GaitOptions options;
  options.integration.steps = steps;
  MechanicsWorkspace ws;
  return gait_displacement(model, parse_gait(spec), options, ws);
}

TEST(Displacement, SmallPurcellCircleMovesHeadFirstByPiRSquaredHx) {
  // science.md §8: a ccw circle of radius r → 0 moves the swimmer by π r² H_x(0) per cycle.
  const Model model = preset("purcell-viscous");
  const double hx0 = 5.0 / 243.0;
  double previous_gap = 0.0;
  for (double r : {0.2, 0.1, 0.05}) {
    const auto d = run(model, "circle:r=" + std::to_string(r));
    const double predicted = std::numbers::pi * r * r * hx0;
    EXPECT_GT(d.exact.x(), 0.0);
    EXPECT_NEAR(d.exact.x() / predicted, 1.0, 3.0 * r * r) << "r=" << r;
    // Stokes and the exact displacement agree to O(r³): the gap falls ≥ 8× per halving.
    const double gap = std::abs(d.exact.x() - d.stokes->x());
    if (previous_gap > 0.0) {
      EXPECT_GT(previous_gap / gap, 7.0) << "r=" << r;
    }
    previous_gap = gap;
  }
}

TEST(Displacement, StokesApproachesTheLinearConnectionForShrinkingLoopsUnderANonlinearLaw) {
  // A rate-independent law is not linear in ṙ, so the exact displacement keeps a gap to any
  // connection-based estimate (reported as exact_minus_linear); Stokes converges to the linear one.
  const Model model = preset("serpenoid-granular");
  double previous = 1.0;
  for (double r : {4.0, 2.0, 1.0}) {
    const auto d = run(model, "circle:r=" + std::to_string(r) + ",cx=1,direction=cw", 200);
    const double relative = std::abs(d.linear.x() - d.stokes->x()) / std::abs(d.linear.x());
    EXPECT_LT(relative, previous) << "r=" << r;
    previous = relative;
  }
  EXPECT_LT(previous, 0.02);
}

// Error of the exact displacement's x at each step count, against a 3200-step reference.
std::vector<double> step_errors(const Model& model, const std::vector<int>& steps) {
  GaitOptions options;
  options.estimate_error = false;
  MechanicsWorkspace ws;
  const FourierGait gait = parse_gait("ellipse:a=6,sigma=0.5,angle=45,direction=cw");
  auto x = [&](int n) {
    options.integration.steps = n;
    return gait_displacement(model, gait, options, ws).exact.x();
  };
  const double reference = x(3200);
  std::vector<double> errors;
  for (int n : steps) errors.push_back(std::abs(x(n) - reference));
  return errors;
}

TEST(Displacement, ExactIntegrationConvergesAtFourthOrderOnSmoothLaws) {
  const auto e = step_errors(preset("serpenoid-viscous"), {25, 50});
  EXPECT_NEAR(std::log2(e[0] / e[1]), 4.0, 0.2) << e[0] << " " << e[1];
}

TEST(Displacement, ExactIntegrationConvergesOnRateIndependentLaws) {
  // Element velocities crossing zero give ξ(φ) kinks (smoothed over ε), so the fourth order shows
  // only once steps resolve them; convergence itself must hold.
  for (const char* name : {"serpenoid-granular", "serpenoid-coulomb"}) {
    const auto e = step_errors(preset(name), {50, 400});
    EXPECT_LT(e[1], e[0] / 100.0) << name;
    EXPECT_LT(e[1], 1e-7) << name;
  }
}

TEST(Displacement, HeadToTailWaveThrustsTheSameWayUnderAllThreeLaws) {
  for (const char* name : {"serpenoid-viscous", "serpenoid-coulomb", "serpenoid-granular"}) {
    const auto d = run(preset(name), "circle:r=5,direction=cw", 200);
    EXPECT_GT(d.exact.x(), 0.01) << name;
    EXPECT_GT(d.stokes->x(), 0.0) << name;
    EXPECT_LT(d.exact_error_estimate, 1e-6) << name;
  }
  const auto reverse = run(preset("serpenoid-granular"), "circle:r=5,direction=ccw", 200);
  EXPECT_LT(reverse.exact.x(), -0.01);
}

TEST(Displacement, LinearEqualsExactForViscousLaws) {
  const auto d = run(preset("serpenoid-viscous"), "ellipse:a=6,sigma=0.3,direction=cw", 100);
  EXPECT_EQ(d.exact.x(), d.linear.x());
  EXPECT_EQ(d.stats.failures, 0);
}

}  // namespace
}  // namespace undulate::mechanics
