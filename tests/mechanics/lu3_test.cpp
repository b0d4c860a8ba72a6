#include "undulate/mechanics/detail/lu3.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include <Eigen/LU>

namespace undulate::mechanics::detail {
namespace {

// Bit for bit, NaNs included: Lu3 is only worth having if it gives Eigen's own numbers.
template <typename M>
bool same_bits(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) return false;
  }
  return true;
}

void expect_eigens_bits(const Eigen::Matrix3d& matrix, const Eigen::Matrix<double, 3, 2>& columns,
                        const Eigen::Vector3d& vector) {
  const Eigen::PartialPivLU<Eigen::Matrix3d> eigen(matrix);
  const Lu3 lu(matrix);
  const Eigen::Matrix<double, 3, 2> expected_columns = eigen.solve(columns);
  const Eigen::Vector3d expected_vector = eigen.solve(vector);
  EXPECT_TRUE(same_bits(lu.solve(columns), expected_columns)) << "matrix\n"
                                                              << matrix << "\ncolumns\n"
                                                              << columns;
  EXPECT_TRUE(same_bits(lu.solve(vector), expected_vector)) << "matrix\n"
                                                            << matrix << "\nvector\n"
                                                            << vector.transpose();
}

TEST(Lu3, SolvesAsEigensPartialPivLuBitForBit) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> small(-2, 2);
  const auto draw = [&](auto& distribution, auto& out) {
    for (Eigen::Index i = 0; i < out.size(); ++i)
      out(i) = static_cast<double>(distribution(random));
  };
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d matrix;
    Eigen::Matrix<double, 3, 2> columns;
    Eigen::Vector3d vector;
    draw(uniform, columns);
    draw(uniform, vector);
    switch (trial % 4) {
      case 0:  // general
        draw(uniform, matrix);
        break;
      case 1: {  // symmetric positive definite, as a viscous stiffness
        Eigen::Matrix3d root;
        draw(uniform, root);
        matrix = root * root.transpose() + 1e-3 * Eigen::Matrix3d::Identity();
        break;
      }
      case 2:  // small integers: ties between pivots, exact zeros, singular matrices
        draw(small, matrix);
        draw(small, vector);
        break;
      default:  // widely scaled rows and columns
        draw(uniform, matrix);
        for (int k = 0; k < 3; ++k) {
          matrix.row(k) *= std::ldexp(1.0, 40 * (k - 1));
          matrix.col(k) *= std::ldexp(1.0, -30 * (k - 1));
        }
    }
    expect_eigens_bits(matrix, columns, vector);
    if (HasFailure()) return;
  }
}

TEST(Lu3, AZeroColumnIsLeftAsEigenLeavesIt) {
  Eigen::Matrix3d matrix;
  matrix << 0.0, 1.0, 2.0, 0.0, 3.0, 4.0, 0.0, 5.0, 7.0;
  Eigen::Matrix<double, 3, 2> columns;
  columns << 1.0, 0.0, 2.0, -0.0, 3.0, 1.0;
  expect_eigens_bits(matrix, columns, Eigen::Vector3d(1.0, 0.0, -2.0));
}

}  // namespace
}  // namespace undulate::mechanics::detail
