#include "undulate/core/se2.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace undulate {
namespace {

Twist random_twist(std::mt19937& rng, double angle_scale = 3.0) {
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  std::uniform_real_distribution<double> a(-angle_scale, angle_scale);
  return {d(rng), d(rng), a(rng)};
}

Pose random_pose(std::mt19937& rng) {
  return Pose::exp(random_twist(rng));
}

void expect_twist_near(const Twist& a, const Twist& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.theta, b.theta, tol);
}

void expect_pose_near(const Pose& a, const Pose& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(wrap_angle(a.theta() - b.theta()), 0.0, tol);
}

TEST(Se2, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Twist xi = random_twist(rng);
    expect_twist_near(Pose::exp(xi).log(), xi, 1e-12);
    const Pose g = random_pose(rng);
    expect_pose_near(Pose::exp(g.log()), g, 1e-12);
  }
}

TEST(Se2, ExpMatchesMatrixExponentialSeries) {
  const Twist xi{0.7, -0.3, 1.1};
  // Matrix exponential by a long Taylor series of the hat matrix.
  Eigen::Matrix3d term = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * hat(xi) / k;
    sum += term;
  }
  EXPECT_TRUE(Pose::exp(xi).matrix().isApprox(sum, 1e-13));
}

TEST(Se2, SmallAngleBranchesAgreeWithClosedForms) {
  // Just above and below the series threshold the two branches must agree to 1e-12.
  for (double theta : {1e-4 * (1 - 1e-9), 1e-4 * (1 + 1e-9), 3e-5, 1e-8, 0.0, -2e-5}) {
    const Twist xi{0.8, -1.3, theta};
    const Pose g = Pose::exp(xi);
    // Closed forms evaluated in long double as the reference.
    const long double t = theta;
    const long double a = t == 0 ? 1.0L : std::sin(t) / t;
    // 1 − cos t = 2 sin²(t/2), free of cancellation.
    const long double b = t == 0 ? 0.0L : 2.0L * std::sin(t / 2) * std::sin(t / 2) / t;
    EXPECT_NEAR(g.x(), static_cast<double>(a * 0.8L - b * -1.3L), 1e-12);
    EXPECT_NEAR(g.y(), static_cast<double>(b * 0.8L + a * -1.3L), 1e-12);
    expect_twist_near(g.log(), xi, 1e-12);
  }
}

TEST(Se2, InverseAndComposition) {
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Pose a = random_pose(rng);
    const Pose b = random_pose(rng);
    const Pose c = random_pose(rng);
    expect_pose_near(a * a.inverse(), Pose::identity(), 1e-12);
    expect_pose_near((a * b) * c, a * (b * c), 1e-12);
    EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
  }
}

TEST(Se2, AdjointIsAHomomorphismAndConjugates) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Pose a = random_pose(rng);
    const Pose b = random_pose(rng);
    EXPECT_TRUE((a * b).adjoint().isApprox(a.adjoint() * b.adjoint(), 1e-12));
    const Twist xi = random_twist(rng, 1.0);
    expect_pose_near(a * Pose::exp(xi) * a.inverse(), Pose::exp(a.adjoint(xi)), 1e-11);
  }
}

TEST(Se2, BracketIsTheCommutatorAntisymmetricAndSatisfiesJacobi) {
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const Twist a = random_twist(rng);
    const Twist b = random_twist(rng);
    const Twist c = random_twist(rng);
    expect_twist_near(bracket(a, b), -bracket(b, a), 1e-14);
    const Twist jacobi =
        bracket(a, bracket(b, c)) + bracket(b, bracket(c, a)) + bracket(c, bracket(a, b));
    expect_twist_near(jacobi, Twist{}, 1e-12);
    const Eigen::Matrix3d commutator = hat(a) * hat(b) - hat(b) * hat(a);
    EXPECT_TRUE(hat(bracket(a, b)).isApprox(commutator, 1e-13) ||
                (hat(bracket(a, b)) - commutator).norm() < 1e-13);
  }
}

TEST(Se2, BracketMatchesScienceConvention) {
  const Twist a{1.0, 2.0, 3.0};
  const Twist b{-1.0, 0.5, 2.0};
  // [a, b] = (a_y b_θ − a_θ b_y, a_θ b_x − a_x b_θ, 0)
  expect_twist_near(bracket(a, b), Twist{2.0 * 2.0 - 3.0 * 0.5, 3.0 * -1.0 - 1.0 * 2.0, 0.0},
                    1e-15);
}

TEST(Se2, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI + 0.1), -M_PI + 0.1, 1e-12);
}

}  // namespace
}  // namespace undulate
