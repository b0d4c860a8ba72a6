#include "undulate/core/lie_integrator.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace undulate {
namespace {

// A time-varying twist whose flow has no closed form; the reference is a very fine Magnus run.
Twist wobbly(double t) {
  return {1.0 + 0.5 * std::cos(t), 0.8 * std::sin(2.0 * t), std::cos(t) + 0.3};
}

double error(const Pose& a, const Pose& b) {
  return std::max({std::abs(a.x() - b.x()), std::abs(a.y() - b.y()),
                   std::abs(wrap_angle(a.theta() - b.theta()))});
}

TEST(LieIntegrator, ConstantTwistIsExactForBothSchemes) {
  const Twist xi{0.3, -0.2, 1.7};
  for (LieScheme scheme : {LieScheme::exponential_midpoint, LieScheme::magnus4}) {
    const Pose g = integrate_body_velocity([&](double) { return xi; }, 0.0, 2.0, {scheme, 7});
    EXPECT_LT(error(g, Pose::exp(2.0 * xi)), 1e-13) << name(scheme);
  }
}

TEST(LieIntegrator, MeasuredConvergenceOrderMatchesTheStatedOrder) {
  const Pose reference = integrate_body_velocity(wobbly, 0.0, 3.0, {LieScheme::magnus4, 20000});
  for (LieScheme scheme : {LieScheme::exponential_midpoint, LieScheme::magnus4}) {
    const double e1 = error(integrate_body_velocity(wobbly, 0.0, 3.0, {scheme, 40}), reference);
    const double e2 = error(integrate_body_velocity(wobbly, 0.0, 3.0, {scheme, 80}), reference);
    const double measured = std::log2(e1 / e2);
    EXPECT_NEAR(measured, order(scheme), 0.25) << name(scheme) << " e1=" << e1 << " e2=" << e2;
  }
}

TEST(LieIntegrator, StartPoseIsLeftMultiplied) {
  const Pose start(1.0, 2.0, 0.5);
  const Pose a = integrate_body_velocity(wobbly, 0.0, 1.0, {LieScheme::magnus4, 50});
  const Pose b = integrate_body_velocity(wobbly, 0.0, 1.0, {LieScheme::magnus4, 50}, start);
  EXPECT_LT(error(start * a, b), 1e-13);
}

}  // namespace
}  // namespace undulate
