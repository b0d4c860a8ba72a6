#include "undulate/mechanics/force_law.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace undulate::mechanics {
namespace {

const ForceLaw kLaws[] = {ViscousLaw{2.0}, CoulombLaw{2.0, 1.0, 1.5},
                          GranularLaw{0.51, 0.28, 4.06}};

TEST(ForceLaw, TurningDerivativeMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (const ForceLaw& law : kLaws) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector2d v(d(rng), d(rng));
      const double angle = 3.0 * d(rng);
      if (std::abs(v.normalized().dot(Eigen::Vector2d(std::cos(angle), std::sin(angle)))) < 0.05) {
        continue;  // the Coulomb μ_f/μ_b switch
      }
      const double h = 1e-6;
      auto at = [&](double a) {
        return element_force(law, v, Eigen::Vector2d(std::cos(a), std::sin(a)), 0.7, 1e-2);
      };
      const Eigen::Vector2d fd = (at(angle + h).force - at(angle - h).force) / (2 * h);
      EXPECT_NEAR((at(angle).turning - fd).norm(), 0.0, 1e-6) << law_name(law);
    }
  }
}

TEST(ForceLaw, AnalyticJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (const ForceLaw& law : kLaws) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector2d v(d(rng), d(rng));
      const double angle = 3.0 * d(rng);
      const Eigen::Vector2d t(std::cos(angle), std::sin(angle));
      // Stay off the μ_f/μ_b switch, where the Coulomb law has a kink.
      if (std::abs(v.normalized().dot(t)) < 0.05) continue;
      const double eps = 1e-2;
      const ElementForce f = element_force(law, v, t, 0.7, eps);
      const double h = 1e-6;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d dv = Eigen::Vector2d::Zero();
        dv(j) = h;
        const Eigen::Vector2d fd = (element_force(law, v + dv, t, 0.7, eps).force -
                                    element_force(law, v - dv, t, 0.7, eps).force) /
                                   (2 * h);
        EXPECT_NEAR((f.jacobian.col(j) - fd).norm(), 0.0, 1e-6) << law_name(law);
      }
    }
  }
}

TEST(ForceLaw, ViscousDragRatio) {
  const Eigen::Vector2d t(1.0, 0.0);
  const auto f = ViscousLaw{3.0}.evaluate({0.5, 2.0}, t, 2.0, 0.0);
  EXPECT_NEAR(f.force.x(), -2.0 * 0.5, 1e-15);
  EXPECT_NEAR(f.force.y(), -2.0 * 3.0 * 2.0, 1e-15);
}

TEST(ForceLaw, CoulombUsesForwardAndBackwardCoefficients) {
  const Eigen::Vector2d t(1.0, 0.0);
  const CoulombLaw law{2.0, 1.0, 1.5};
  EXPECT_NEAR(law.evaluate({1.0, 0.0}, t, 1.0, 1e-9).force.x(), -1.0, 1e-9);
  EXPECT_NEAR(law.evaluate({-1.0, 0.0}, t, 1.0, 1e-9).force.x(), 1.5, 1e-9);
  EXPECT_NEAR(law.evaluate({0.0, 3.0}, t, 1.0, 1e-9).force.y(), -2.0, 1e-9);
}

TEST(ForceLaw, GranularMatchesTheMaladenFormAndItsAnisotropy) {
  const GranularLaw law;
  const Eigen::Vector2d t(1.0, 0.0);
  const double psi = 0.6;
  const Eigen::Vector2d v(std::cos(psi), std::sin(psi));
  const auto f = law.evaluate(v, t, 1.0, 1e-12).force;
  const double beta0 = std::atan(law.gamma0 * std::sin(psi));
  EXPECT_NEAR(-f.y(), law.c_s * std::sin(beta0) + law.c_f * std::sin(psi), 1e-10);
  EXPECT_NEAR(-f.x(), law.c_f * std::cos(psi), 1e-10);
  const double perpendicular = -law.evaluate({0.0, 1.0}, t, 1.0, 1e-12).force.y();
  const double parallel = -law.evaluate({1.0, 0.0}, t, 1.0, 1e-12).force.x();
  EXPECT_NEAR(perpendicular / parallel, 2.77, 0.01);
}

TEST(ForceLaw, RateIndependentLawsAreHomogeneousOfDegreeZeroInSpeed) {
  const Eigen::Vector2d t(0.6, 0.8);
  for (const ForceLaw& law : {kLaws[1], kLaws[2]}) {
    const auto slow = element_force(law, {0.3, -0.2}, t, 1.0, 1e-9).force;
    const auto fast = element_force(law, {3.0, -2.0}, t, 1.0, 1e-9).force;
    EXPECT_NEAR((slow - fast).norm(), 0.0, 1e-7) << law_name(law);
  }
}

}  // namespace
}  // namespace undulate::mechanics
