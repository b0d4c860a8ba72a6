#include "undulate/mechanics/hodge.hpp"

#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

using VectorFunction = std::function<Eigen::Vector2d(const Eigen::Vector2d&)>;

FieldGrid square(int points) {
  return {{-1.0, 1.0}, {-1.0, 1.0}, points, points};
}

// [−1, 2] × [−0.5, 0.5] on points1 × points2 nodes: unequal spacings along the axes.
FieldGrid oblong(int points1, int points2) {
  return {{-1.0, 2.0}, {-0.5, 0.5}, points1, points2};
}

GridVectorField sample(const FieldGrid& grid, const VectorFunction& f) {
  GridVectorField out{Eigen::VectorXd(grid.size()), Eigen::VectorXd(grid.size())};
  for (int k = 0; k < grid.size(); ++k) {
    const Eigen::Vector2d value = f(grid.shape(k));
    out.u(k) = value.x();
    out.v(k) = value.y();
  }
  return out;
}

GridVectorField minus(const GridVectorField& a, const GridVectorField& b) {
  return {a.u - b.u, a.v - b.v};
}

// ∇φ of the radial potential with ∇²φ = (1 − ρ²/R²)³ inside ρ < R and 0 outside, regular at the
// centre: the free-space potential G ∗ ∇²φ itself (φ' = (R²/8ρ)(1 − (1 − ρ²/R²)⁴), R²/8ρ outside).
Eigen::Vector2d bump_gradient(const Eigen::Vector2d& r, const Eigen::Vector2d& centre, double R) {
  const Eigen::Vector2d d = r - centre;
  const double rho2 = d.squaredNorm();
  if (rho2 == 0.0) return Eigen::Vector2d::Zero();
  const double q = std::max(0.0, 1.0 - rho2 / (R * R));
  // φ'(ρ)/ρ · d.
  return (R * R / (8.0 * rho2)) * (1.0 - q * q * q * q) * d;
}

// The three analytic parts on [−1, 1]²: a source bump (curl-free), a vortex bump
// (divergence-free, r = (∂ψ/∂r₂, −∂ψ/∂r₁) of ψ = −1.5 φ_bump), and a harmonic gradient.
Eigen::Vector2d gradient_part(const Eigen::Vector2d& r) {
  return 2.0 * bump_gradient(r, {-0.3, 0.2}, 0.5);
}
Eigen::Vector2d rotational_part(const Eigen::Vector2d& r) {
  const Eigen::Vector2d g = -1.5 * bump_gradient(r, {0.35, -0.25}, 0.45);
  return {g.y(), -g.x()};
}
Eigen::Vector2d harmonic_part(const Eigen::Vector2d& r) {
  // ∇ of 0.05x + 0.02(x² − y²) + 0.01xy.
  return {0.05 + 0.04 * r.x() + 0.01 * r.y(), -0.04 * r.y() + 0.01 * r.x()};
}

struct Errors {
  double curl_free, divergence_free, harmonic;
};

Errors natural_errors(int points) {
  const FieldGrid grid = square(points);
  const GridVectorField d = sample(grid, gradient_part);
  const GridVectorField r = sample(grid, rotational_part);
  const GridVectorField h = sample(grid, harmonic_part);
  const GridVectorField total{d.u + r.u + h.u, d.v + r.v + h.v};
  const HodgeDecomposition parts = natural_hodge_decomposition(grid, total);
  const double norm = grid_l2_norm(grid, total);
  return {grid_l2_norm(grid, minus(parts.curl_free, d)) / norm,
          grid_l2_norm(grid, minus(parts.divergence_free, r)) / norm,
          grid_l2_norm(grid, minus(parts.harmonic, h)) / norm};
}

TEST(Hodge, DivergenceAndCurlAreExactOnQuadraticFields) {
  const FieldGrid grid = square(7);
  // u = x² + 3xy, v = y² − x²: ∇·V = 2x + 3y + 2y, ∇×V = −2x − 3x.
  const GridVectorField field = sample(grid, [](const Eigen::Vector2d& r) {
    return Eigen::Vector2d(r.x() * r.x() + 3.0 * r.x() * r.y(), r.y() * r.y() - r.x() * r.x());
  });
  const Eigen::VectorXd divergence = grid_divergence(grid, field);
  const Eigen::VectorXd curl = grid_curl(grid, field);
  for (int k = 0; k < grid.size(); ++k) {
    const Eigen::Vector2d r = grid.shape(k);
    EXPECT_NEAR(divergence(k), 2.0 * r.x() + 5.0 * r.y(), 1e-12);
    EXPECT_NEAR(curl(k), -5.0 * r.x(), 1e-12);
  }
}

// The natural decomposition recovers each analytic part; the relative L² errors (of ‖V‖) on 41²
// and 81² nodes and the order they give are stated in docs/mechanics.md.
TEST(Hodge, NaturalDecompositionRecoversAnalyticParts) {
  const Errors coarse = natural_errors(41);
  const Errors fine = natural_errors(81);
  std::printf(
      "natural HHD relative L2 errors, 41: d %.3e r %.3e h %.3e; 81: d %.3e r %.3e h %.3e\n",
      coarse.curl_free, coarse.divergence_free, coarse.harmonic, fine.curl_free,
      fine.divergence_free, fine.harmonic);
  const auto order = [](double a, double b) { return std::log2(a / b); };
  std::printf("orders: d %.2f r %.2f h %.2f\n", order(coarse.curl_free, fine.curl_free),
              order(coarse.divergence_free, fine.divergence_free),
              order(coarse.harmonic, fine.harmonic));
  EXPECT_LT(fine.curl_free, 5e-3);
  EXPECT_LT(fine.divergence_free, 5e-3);
  EXPECT_LT(fine.harmonic, 5e-3);
  EXPECT_GT(order(coarse.curl_free, fine.curl_free), 1.5);
  EXPECT_GT(order(coarse.divergence_free, fine.divergence_free), 1.5);
}

// The decomposition's sums Σ_k' ∇G(r_k − r_k') w_k' s_k' (trapezoid weights w, s the grid
// divergence or curl; the own cell in closed form) written out node by node, on grids of
// unequal, odd and even sizes and spacings: 13 × 8 (periods 25 × 15, the smallest 2^a 3^b 5^c of
// at least 2n − 1), 12 × 11 (periods 25 × 25 where 24 would be the smallest: the cheaper
// transform length) and 9 × 9 (periods 18 × 18: even, whose middle frequency is its own mirror
// in the kernels' split).
class HodgeOnGrid : public ::testing::TestWithParam<std::array<int, 2>> {};

TEST_P(HodgeOnGrid, TheConvolutionByFftEqualsTheSumOverEveryNode) {
  const FieldGrid grid = oblong(GetParam()[0], GetParam()[1]);
  const GridVectorField field = sample(grid, [](const Eigen::Vector2d& r) {
    return Eigen::Vector2d(std::sin(2.0 * r.x() + r.y()), r.x() * r.y() * r.y() - std::cos(r.y()));
  });
  const Eigen::VectorXd divergence = grid_divergence(grid, field);
  const Eigen::VectorXd curl = grid_curl(grid, field);
  const double h1 = 3.0 / (grid.points1 - 1), h2 = 1.0 / (grid.points2 - 1);
  auto corner = [](double a, double b) {  // ∫₀ᵃ∫₀ᵇ x / (x² + y²) dy dx
    return a <= 0.0 || b <= 0.0 ? 0.0
                                : a * std::atan(b / a) + 0.5 * b * std::log1p(a * a / (b * b));
  };
  const HodgeDecomposition parts = natural_hodge_decomposition(grid, field);
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < grid.size(); ++k) {
    const int i = k % grid.points1, j = k / grid.points1;
    Eigen::Vector2d d = Eigen::Vector2d::Zero(), q = Eigen::Vector2d::Zero();
    for (int source = 0; source < grid.size(); ++source) {
      const int ii = source % grid.points1, jj = source / grid.points1;
      const double w = (ii == 0 || ii == grid.points1 - 1 ? 0.5 : 1.0) * h1 *
                       (jj == 0 || jj == grid.points2 - 1 ? 0.5 : 1.0) * h2;
      const Eigen::Vector2d delta((i - ii) * h1, (j - jj) * h2);
      if (source == k) continue;
      const Eigen::Vector2d kernel = delta / (2.0 * std::numbers::pi * delta.squaredNorm());
      d += kernel * w * divergence(source);
      q += kernel * w * curl(source);
    }
    const double left = i > 0 ? 0.5 * h1 : 0.0, right = i < grid.points1 - 1 ? 0.5 * h1 : 0.0;
    const double down = j > 0 ? 0.5 * h2 : 0.0, up = j < grid.points2 - 1 ? 0.5 * h2 : 0.0;
    const Eigen::Vector2d own =
        -Eigen::Vector2d(
            corner(right, up) + corner(right, down) - corner(left, up) - corner(left, down),
            corner(up, right) + corner(up, left) - corner(down, right) - corner(down, left)) /
        (2.0 * std::numbers::pi);
    d += own * divergence(k);
    q += own * curl(k);
    worst = std::max({worst, std::abs(parts.curl_free.u(k) - d.x()),
                      std::abs(parts.curl_free.v(k) - d.y()),
                      std::abs(parts.divergence_free.u(k) + q.y()),
                      std::abs(parts.divergence_free.v(k) - q.x())});
    scale = std::max({scale, d.norm(), q.norm()});
  }
  EXPECT_GT(scale, 0.1);
  EXPECT_LT(worst, 1e-13 * scale);
}

INSTANTIATE_TEST_SUITE_P(Grids, HodgeOnGrid,
                         ::testing::Values(std::array<int, 2>{13, 8}, std::array<int, 2>{12, 11},
                                           std::array<int, 2>{9, 9}));

void expect_same_bits(const HodgeDecomposition& a, const HodgeDecomposition& b) {
  for (auto part : {&HodgeDecomposition::curl_free, &HodgeDecomposition::divergence_free,
                    &HodgeDecomposition::harmonic}) {
    EXPECT_EQ((a.*part).u, (b.*part).u);
    EXPECT_EQ((a.*part).v, (b.*part).v);
  }
}

// Several fields decomposed in one call (as connection_shares does the three rows) give each
// field's decomposition alone, to the bit.
TEST(Hodge, SeveralFieldsAtOnceAreDecomposedAsEachAlone) {
  const FieldGrid grid = oblong(13, 8);
  std::vector<GridVectorField> fields;
  for (double a : {0.3, -1.1, 2.0}) {
    fields.push_back(sample(grid, [a](const Eigen::Vector2d& r) {
      return Eigen::Vector2d(std::sin(a * r.x()) + r.y() * r.y(), a * r.x() * r.y());
    }));
  }
  const NaturalHodge hodge(grid);
  const std::vector<HodgeDecomposition> together = hodge.decompose(fields);
  ASSERT_EQ(together.size(), fields.size());
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const HodgeDecomposition alone = hodge.decompose(fields[f]);
    expect_same_bits(together[f], alone);
  }
}

// The decomposition's loops split its rows and columns over the threads, each computed alone:
// the same bits on one thread as on three.
TEST(Hodge, TheDecompositionIsTheSameOnAnyNumberOfThreads) {
  const FieldGrid grid = oblong(13, 8);
  const GridVectorField field = sample(grid, [](const Eigen::Vector2d& r) {
    return Eigen::Vector2d(std::sin(2.0 * r.x()) * r.y(), std::cos(r.x() + r.y()));
  });
  const NaturalHodge hodge(grid);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const HodgeDecomposition one = hodge.decompose(field);
  omp_set_num_threads(3);
  const HodgeDecomposition three = hodge.decompose(field);
  omp_set_num_threads(threads);
  expect_same_bits(one, three);
}

// No fields, none decomposed; a field of the wrong size among them is refused before any work.
TEST(Hodge, SeveralFieldsAtOnceAreCheckedFirst) {
  const FieldGrid grid = oblong(13, 8);
  const NaturalHodge hodge(grid);
  EXPECT_TRUE(hodge.decompose(std::vector<GridVectorField>{}).empty());
  std::vector<GridVectorField> fields(
      2, sample(grid, [](const Eigen::Vector2d& r) { return Eigen::Vector2d(r.y(), -r.x()); }));
  fields[1].v.resize(grid.size() - 1);
  EXPECT_THROW(hodge.decompose(fields), InputError);
}

// connection_shares decomposes the rows of A that are not zero everywhere (here x and θ, in one
// call) and gives the zero row zero shares.
TEST(Hodge, ConnectionSharesSkipAZeroRow) {
  const FieldGrid grid = oblong(13, 8);
  Field field;
  field.grid = grid;
  field.points.resize(static_cast<std::size_t>(grid.size()));
  for (int k = 0; k < grid.size(); ++k) {
    const Eigen::Vector2d r = grid.shape(k);
    auto& a = field.points[static_cast<std::size_t>(k)].connection;
    a << std::sin(r.x()) + r.y(), r.x() * r.y(), 0.0, 0.0, r.y() * r.y(), std::cos(r.x() - r.y());
  }
  const std::array<DecompositionShares, 3> shares = connection_shares(field);
  EXPECT_EQ(shares[1].norm, 0.0);
  EXPECT_EQ(shares[1].curl_free + shares[1].divergence_free + shares[1].harmonic, 0.0);
  const ConnectionRows rows = connection_rows(field);
  const NaturalHodge hodge(grid);
  for (std::size_t c : {std::size_t{0}, std::size_t{2}}) {
    const double norm = grid_l2_norm(grid, rows[c]);
    const HodgeDecomposition parts = hodge.decompose(rows[c]);
    EXPECT_EQ(shares[c].norm, norm);
    EXPECT_EQ(shares[c].curl_free, grid_l2_norm(grid, parts.curl_free) / norm);
    EXPECT_EQ(shares[c].divergence_free, grid_l2_norm(grid, parts.divergence_free) / norm);
    EXPECT_EQ(shares[c].harmonic, grid_l2_norm(grid, parts.harmonic) / norm);
  }
}

// The trapezoid rule is exact where |V|² is linear: V = (√(x + 1), 2) over [−1, 2] × [−0.5, 0.5]
// has ‖V‖² = ∫(x + 1) dx + 4 · 3 = 4.5 + 12.
TEST(Hodge, TheL2NormIsExactWhereTheSquaredLengthIsLinear) {
  const FieldGrid grid = oblong(13, 8);
  const GridVectorField field = sample(
      grid, [](const Eigen::Vector2d& r) { return Eigen::Vector2d(std::sqrt(r.x() + 1.0), 2.0); });
  EXPECT_NEAR(grid_l2_norm(grid, field), std::sqrt(16.5), 1e-13);
}

// V = ∇φ₀ + r, r divergence-free and tangent to the boundary: the Neumann potential is φ₀.
TEST(Hodge, NeumannPotentialRecoversTheGradientPart) {
  const auto phi0 = [](const Eigen::Vector2d& r) {
    return std::sin(1.3 * r.x()) * std::cos(0.7 * r.y()) + 0.4 * r.x() * r.y() * r.y();
  };
  const auto field_at = [](const Eigen::Vector2d& r) {
    const double pi = std::numbers::pi;
    const Eigen::Vector2d gradient(
        1.3 * std::cos(1.3 * r.x()) * std::cos(0.7 * r.y()) + 0.4 * r.y() * r.y(),
        -0.7 * std::sin(1.3 * r.x()) * std::sin(0.7 * r.y()) + 0.8 * r.x() * r.y());
    // ψ = sin(π(x+1)/2) sin(π(y+1)/2) vanishes on the boundary; r = (∂ψ/∂y, −∂ψ/∂x).
    const double a = 0.5 * pi * (r.x() + 1.0);
    const double b = 0.5 * pi * (r.y() + 1.0);
    const Eigen::Vector2d rotational(0.5 * pi * std::sin(a) * std::cos(b),
                                     -0.5 * pi * std::cos(a) * std::sin(b));
    return Eigen::Vector2d(gradient + rotational);
  };
  double previous = 0.0;
  for (int points : {41, 81}) {
    const FieldGrid grid = square(points);
    const Eigen::VectorXd phi = neumann_potential(grid, sample(grid, field_at));
    const double offset = phi0(Eigen::Vector2d::Zero());
    const GridVectorField slope = grid_gradient(grid, phi);
    double error = 0.0;
    double slope_error = 0.0;
    for (int k = 0; k < grid.size(); ++k) {
      const Eigen::Vector2d r = grid.shape(k);
      error = std::max(error, std::abs(phi(k) - (phi0(r) - offset)));
      const Eigen::Vector2d exact(
          1.3 * std::cos(1.3 * r.x()) * std::cos(0.7 * r.y()) + 0.4 * r.y() * r.y(),
          -0.7 * std::sin(1.3 * r.x()) * std::sin(0.7 * r.y()) + 0.8 * r.x() * r.y());
      slope_error = std::max(slope_error, (Eigen::Vector2d(slope.u(k), slope.v(k)) - exact).norm());
    }
    std::printf("Neumann potential max nodal error, %d points: %.3e (its gradient %.3e)\n", points,
                error, slope_error);
    EXPECT_LT(error, 2e-3);
    EXPECT_LT(slope_error, 5e-3);
    if (previous > 0.0) {
      std::printf("order %.2f\n", std::log2(previous / error));
      EXPECT_GT(std::log2(previous / error), 1.8);
    }
    previous = error;
  }
}

TEST(Hodge, InterpolationIsExactOnQuadraticsWithItsGradient) {
  const FieldGrid grid = square(9);
  Eigen::VectorXd values(grid.size());
  const auto f = [](const Eigen::Vector2d& r) { return 1.0 + r.x() - 2.0 * r.x() * r.y(); };
  for (int k = 0; k < grid.size(); ++k) values(k) = f(grid.shape(k));
  Eigen::Vector2d gradient;
  // Inside, in an edge cell and at a corner node.
  for (const Eigen::Vector2d& r :
       {Eigen::Vector2d(0.13, -0.41), Eigen::Vector2d(-0.93, 0.97), Eigen::Vector2d(1.0, -1.0)}) {
    EXPECT_NEAR(grid_interpolate(grid, values, r, &gradient), f(r), 1e-12);
    EXPECT_NEAR(gradient.x(), 1.0 - 2.0 * r.y(), 1e-12);
    EXPECT_NEAR(gradient.y(), -2.0 * r.x(), 1e-12);
  }
  // Outside: the edge's value, no slope across the edge.
  EXPECT_NEAR(grid_interpolate(grid, values, Eigen::Vector2d(1.5, 0.5), &gradient),
              f(Eigen::Vector2d(1.0, 0.5)), 1e-12);
  EXPECT_EQ(gradient.x(), 0.0);
}

TEST(Hodge, BadGridsAreInputErrors) {
  FieldGrid grid = square(2);
  const GridVectorField field{Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4)};
  EXPECT_THROW(grid_divergence(grid, field), InputError);
  grid = square(5);
  EXPECT_THROW(natural_hodge_decomposition(grid, field), InputError);
  EXPECT_THROW(neumann_potential(grid, field), InputError);
}

}  // namespace
}  // namespace undulate::mechanics
