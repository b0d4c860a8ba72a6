#include "undulate/mechanics/body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace undulate::mechanics {
namespace {

TEST(GaussLegendre, IntegratesPolynomialsOfDegreeTwoNMinusOneExactly) {
  for (int n = 1; n <= 8; ++n) {
    std::vector<double> x, w;
    gauss_legendre(n, x, w);
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += w[i] * std::pow(x[i], degree);
      EXPECT_NEAR(sum, 1.0 / (degree + 1), 1e-14) << "n=" << n << " degree=" << degree;
    }
  }
}

TEST(CurvatureMode, IntegralsMatchQuadrature) {
  for (const CurvatureMode mode : {CurvatureMode{CurvatureMode::Kind::sine, 0.65},
                                   CurvatureMode{CurvatureMode::Kind::cosine, 1.3},
                                   CurvatureMode{CurvatureMode::Kind::power, 2.0}}) {
    std::vector<double> x, w;
    gauss_legendre(12, x, w);
    const double s = 0.73;
    double sum = 0.0;
    for (int i = 0; i < 12; ++i) sum += s * w[i] * mode.value(s * x[i]);
    EXPECT_NEAR(mode.integral(s), sum, 1e-13);
  }
}

TEST(Body, StraightBackboneInComMeanFrame) {
  const Body body = Body::curvature_backbone(serpenoid_modes(1.0), 10, {}, 1);
  BodyState state;
  body.evaluate(Eigen::Vector2d::Zero(), state);
  for (int q = 0; q < 10; ++q) {
    EXPECT_NEAR(state.position(0, q), 0.5 - (q + 0.5) / 10.0, 1e-15);
    EXPECT_NEAR(state.position(1, q), 0.0, 1e-15);
    EXPECT_NEAR(state.tangent(0, q), 1.0, 1e-15);
  }
  EXPECT_NEAR(state.length.sum(), 1.0, 1e-15);
}

TEST(Body, ConstantCurvatureClosesIntoACircleOfRadiusOneOverKappa) {
  // κ = 2π BL⁻¹ on a 1 BL body: a full circle of radius 1/(2π) about the centre of mass.
  const Body body = Body::curvature_backbone({{CurvatureMode::Kind::power, 0.0}}, 2000, {}, 1);
  BodyState state;
  body.evaluate(Eigen::VectorXd::Constant(1, 2.0 * std::numbers::pi), state);
  const double radius = 1.0 / (2.0 * std::numbers::pi);
  for (int q = 0; q < state.size(); q += 97) {
    EXPECT_NEAR(state.position.col(q).norm(), radius, 1e-6);
    // The tangent is perpendicular to the radius vector.
    EXPECT_NEAR(state.position.col(q).dot(state.tangent.col(q)), 0.0, 1e-6);
  }
}

void expect_jacobian_matches_finite_differences(const Body& body, const Eigen::VectorXd& r) {
  BodyState state, plus, minus;
  body.evaluate(r, state);
  const double h = 1e-6;
  for (int j = 0; j < r.size(); ++j) {
    Eigen::VectorXd rp = r, rm = r;
    rp(j) += h;
    rm(j) -= h;
    body.evaluate(rp, plus);
    body.evaluate(rm, minus);
    const Eigen::Matrix2Xd fd = (plus.position - minus.position) / (2 * h);
    for (int q = 0; q < state.size(); ++q) {
      EXPECT_NEAR(state.position_jacobian(2 * q, j), fd(0, q), 1e-8);
      EXPECT_NEAR(state.position_jacobian(2 * q + 1, j), fd(1, q), 1e-8);
    }
  }
}

TEST(Body, PositionJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-5.0, 5.0);
  const Eigen::Vector2d r(d(rng), d(rng));
  expect_jacobian_matches_finite_differences(
      Body::curvature_backbone(serpenoid_modes(0.65), 32, {}, 2), r);
  expect_jacobian_matches_finite_differences(
      Body::curvature_backbone(serpenoid_modes(1.0), 16, {BodyFrame::Kind::material_point, 0.3, {}},
                               1),
      r);
  Eigen::MatrixXd basis(3, 2);
  basis << 1.0, 0.0, 0.5, 0.5, 0.0, 1.0;
  expect_jacobian_matches_finite_differences(Body::link_chain({1.0, 2.0, 1.0, 1.5}, basis, {}, 3),
                                             Eigen::Vector2d(0.4, -0.9));
}

// Each segment centre's and material point's ∂²p/∂r_i∂r_j against central differences of its
// ∂p/∂r.
void expect_position_hessians_match_finite_differences(const Body& body, const Eigen::VectorXd& r) {
  const std::vector<MaterialPoint> points = {body.material_point(0.0), body.material_point(0.37),
                                             body.material_point(1.0)};
  BodyState state, plus, minus;
  body.evaluate(r, state, points, true);
  Eigen::MatrixXd segments, material;
  body.position_hessians(state, points, segments, material);
  const auto m = r.size();
  ASSERT_EQ(segments.rows(), 2 * body.segment_count());
  ASSERT_EQ(material.rows(), 2 * static_cast<Eigen::Index>(points.size()));
  ASSERT_EQ(segments.cols(), m * m);
  const double h = 1e-5;
  double scale = 0.0, worst = 0.0;
  auto compare = [&](const Eigen::MatrixXd& exact, int index, const MaterialFrame& p,
                     const MaterialFrame& q, int i) {
    const Eigen::Matrix2Xd fd = (p.position_jacobian - q.position_jacobian) / (2 * h);
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector2d e = exact.block<2, 1>(2 * index, i * m + j);
      scale = std::max(scale, e.cwiseAbs().maxCoeff());
      worst = std::max(worst, (e - fd.col(j)).cwiseAbs().maxCoeff());
    }
  };
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd rp = r, rm = r;
    rp(i) += h;
    rm(i) -= h;
    body.evaluate(rp, plus, points, true);
    body.evaluate(rm, minus, points, true);
    for (int k = 0; k < body.segment_count(); ++k) {
      const auto index = static_cast<std::size_t>(k);
      compare(segments, k, plus.segments[index], minus.segments[index], i);
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      compare(material, static_cast<int>(k), plus.material[k], minus.material[k], i);
    }
  }
  EXPECT_GT(scale, 1e-3);
  EXPECT_LT(worst, 1e-8 * scale) << "scale " << scale;
}

TEST(Body, PositionHessiansMatchFiniteDifferences) {
  expect_position_hessians_match_finite_differences(
      Body::curvature_backbone(serpenoid_modes(0.65), 32, {}, 2), Eigen::Vector2d(4.2, -2.5));
  expect_position_hessians_match_finite_differences(
      Body::curvature_backbone(serpenoid_modes(1.0), 16, {BodyFrame::Kind::material_point, 0.3, {}},
                               1),
      Eigen::Vector2d(-3.0, 5.5));
  Eigen::MatrixXd basis(3, 2);
  basis << 1.0, 0.0, 0.5, 0.5, 0.0, 1.0;
  expect_position_hessians_match_finite_differences(
      Body::link_chain({1.0, 2.0, 1.0, 1.5}, basis, {BodyFrame::Kind::material_point, 0.5, {}}, 3),
      Eigen::Vector2d(0.4, -0.9));
  Eigen::MatrixXd three(3, 3);
  three << 1.0, 0.0, 0.2, 0.5, 0.5, 0.0, 0.0, 1.0, -0.7;
  expect_position_hessians_match_finite_differences(
      Body::link_chain({1.0, 2.0, 1.0, 1.5}, three, {}, 1), Eigen::Vector3d(0.4, -0.9, 1.1));
}

TEST(Body, PositionHessiansNeedTheFramesTheyDifferentiate) {
  const Body body = Body::curvature_backbone(serpenoid_modes(1.0), 8, {}, 1);
  BodyState state;
  Eigen::MatrixXd segments, material;
  body.evaluate(Eigen::Vector2d(1.0, 2.0), state);
  EXPECT_THROW(body.position_hessians(state, {}, segments, material), std::invalid_argument);
  body.evaluate(Eigen::Vector2d(1.0, 2.0), state, {}, true);
  EXPECT_NO_THROW(body.position_hessians(state, {}, segments, material));
  EXPECT_THROW(body.position_hessians(state, {body.material_point(0.5)}, segments, material),
               std::invalid_argument);
}

TEST(Body, PurcellChainHasItsFrameOnTheMiddleLink) {
  const Body body = Body::link_chain({1, 1, 1}, Eigen::Matrix2d::Identity(),
                                     {BodyFrame::Kind::material_point, 0.5, {}}, 2);
  BodyState state;
  const double a1 = 0.4;
  const double a2 = -0.3;
  body.evaluate(Eigen::Vector2d(a1, a2), state);
  // Points 2, 3 lie on the middle link: on the x axis, symmetric about the origin.
  EXPECT_NEAR(state.position(1, 2), 0.0, 1e-15);
  EXPECT_NEAR(state.position(0, 2), -state.position(0, 3), 1e-15);
  // α_j = θ_{j+1} − θ_j: the head link's heading is −α₁, the tail link's +α₂.
  EXPECT_NEAR(std::atan2(state.tangent(1, 0), state.tangent(0, 0)), -a1, 1e-15);
  EXPECT_NEAR(std::atan2(state.tangent(1, 5), state.tangent(0, 5)), a2, 1e-15);
}

}  // namespace
}  // namespace undulate::mechanics
