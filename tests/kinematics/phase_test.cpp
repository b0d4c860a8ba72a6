#include "undulate/kinematics/phase.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace undulate::kinematics {
namespace {

// A non-integer number of cycles on a trend: the hardest case for the FFT's periodicity.
TEST(Hilbert, PhaseOfACosineIsLinearAwayFromTheEndsForAnyLength) {
  for (int n : {256, 301, 997}) {
    Eigen::VectorXd x(n);
    const double f = 7.3 / n;
    for (int i = 0; i < n; ++i)
      x(i) = 2.0 + 0.01 * i + std::cos(2 * std::numbers::pi * f * i + 0.7);
    const Eigen::VectorXd phase = instantaneous_phase(x);
    for (int i = n / 10; i < n - n / 10; i += 7) {
      EXPECT_NEAR(
          std::remainder(phase(i) - (2 * std::numbers::pi * f * i + 0.7), 2 * std::numbers::pi),
          0.0, 0.08)
          << "n=" << n << " i=" << i;
    }
    const Eigen::VectorXd frequency = instantaneous_frequency(phase, 100.0);
    EXPECT_NEAR(frequency(n / 2), f * 100.0, 0.03 * f * 100.0);
  }
}

TEST(Circular, MeanResultantAndRayleighAgainstTextbookValues) {
  // Zar (1999), Biostatistical Analysis, example 26.2/27.1 style check: identical angles give
  // R = 1, s.d. 0; uniform angles R ≈ 0 and p ≈ 1.
  const CircularSummary same = circular_summary({0.5, 0.5, 0.5, 0.5});
  EXPECT_NEAR(same.mean, 0.5, 1e-12);
  EXPECT_NEAR(same.resultant_length, 1.0, 1e-12);
  EXPECT_NEAR(same.standard_deviation, 0.0, 1e-6);
  std::vector<double> uniform;
  for (int k = 0; k < 12; ++k) uniform.push_back(2 * std::numbers::pi * k / 12);
  EXPECT_NEAR(circular_summary(uniform).resultant_length, 0.0, 1e-12);
  EXPECT_NEAR(circular_summary(uniform).rayleigh_p, 1.0, 1e-9);
  // Rayleigh p for n = 10, R = 0.5: Z = 2.5; Zar's approximation gives p ≈ 0.0789 (the exact
  // large-n value exp(−Z) = 0.082).
  EXPECT_NEAR(rayleigh_p_value(10, 0.5), 0.0789, 0.0015);
  EXPECT_NEAR(circular_summary({3.1, -3.1}).mean, std::numbers::pi, 0.05);  // wraps through ±π
}

}  // namespace
}  // namespace undulate::kinematics
