#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

// Not installed: the bits of Eigen 3.4's small LU, for the library's own hot loop.
namespace undulate::mechanics::detail {

/// Eigen::PartialPivLU<Eigen::Matrix3d> and its solves, written out with Eigen 3.4's operations
/// in its order, so with its bits (tests/mechanics/lu3_test.cpp compares the two): for a 3 × 2
/// right-hand side Eigen takes its general blocked triangular solve, packing and blocking: with
/// the factorisation, 8 % of a viscous field's time (docs/performance.md ¹⁹). The factorisation
/// is unblocked_lu's (the pivot: the first entry of largest magnitude; an exactly zero column is
/// left, as Eigen leaves it); the 3 × 2 solve is triangular_solve_matrix's (column by column, the
/// upper diagonal as a reciprocal); the vector solve is Eigen's unrolled one for fixed sizes (row
/// by row, dividing).
class Lu3 {
 public:
  explicit Lu3(const Eigen::Matrix3d& matrix) : lu_(matrix) {
    for (int k = 0; k < 2; ++k) {
      int pivot = k;
      for (int i = k + 1; i < 3; ++i) {
        if (std::abs(lu_(i, k)) > std::abs(lu_(pivot, k))) pivot = i;
      }
      swaps_[static_cast<std::size_t>(k)] = pivot;
      if (lu_(pivot, k) != 0.0) {
        if (pivot != k) lu_.row(k).swap(lu_.row(pivot));
        for (int i = k + 1; i < 3; ++i) lu_(i, k) /= lu_(k, k);
      }
      for (int j = k + 1; j < 3; ++j) {
        for (int i = k + 1; i < 3; ++i) lu_(i, j) -= lu_(i, k) * lu_(k, j);
      }
    }
  }

  Eigen::Matrix<double, 3, 2> solve(Eigen::Matrix<double, 3, 2> b) const {
    permute(b);
    for (int j = 0; j < 2; ++j) {
      auto x = b.col(j);
      x(1) -= x(0) * lu_(1, 0);
      x(2) -= x(0) * lu_(2, 0);
      x(2) -= x(1) * lu_(2, 1);
      x(2) *= 1.0 / lu_(2, 2);
      x(0) -= x(2) * lu_(0, 2);
      x(1) -= x(2) * lu_(1, 2);
      x(1) *= 1.0 / lu_(1, 1);
      x(0) -= x(1) * lu_(0, 1);
      x(0) *= 1.0 / lu_(0, 0);
    }
    return b;
  }

  Eigen::Vector3d solve(Eigen::Vector3d x) const {
    permute(x);
    x(1) -= lu_(1, 0) * x(0);
    x(2) -= lu_(2, 0) * x(0) + lu_(2, 1) * x(1);
    x(2) /= lu_(2, 2);
    x(1) = (x(1) - lu_(1, 2) * x(2)) / lu_(1, 1);
    x(0) = (x(0) - (lu_(0, 1) * x(1) + lu_(0, 2) * x(2))) / lu_(0, 0);
    return x;
  }

 private:
  template <typename Rows>
  void permute(Rows& b) const {
    for (int k = 0; k < 2; ++k) {
      if (swaps_[static_cast<std::size_t>(k)] != k)
        b.row(k).swap(b.row(swaps_[static_cast<std::size_t>(k)]));
    }
  }

  Eigen::Matrix3d lu_;
  std::array<int, 2> swaps_{};
};

}  // namespace undulate::mechanics::detail
