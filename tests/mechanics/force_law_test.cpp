#include "undulate/mechanics/force_law.hpp"
#include "undulate/mechanics/vector_isa.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace undulate::mechanics {
namespace {

const ForceLaw kLaws[] = {ViscousLaw{2.0}, CoulombLaw{2.0, 1.0, 1.5},
                          GranularLaw{0.51, 0.28, 4.06}};

// ∫ u^k f du (k = 0, 1, 2) along an interval from the pointwise law (frame t = e_x): a
// 20000-panel two-point Gauss rule.
template <class Law>
SegmentForce integrated_pointwise(const Law& law, const SegmentVelocity& v, double eps) {
  SegmentForce sum = SegmentForce::Zero();
  const int panels = 20000;
  const double h = (v.ub - v.ua) / panels;
  for (int k = 0; k < panels; ++k) {
    for (const double x : {-1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)}) {
      const double u = v.ua + (k + 0.5 + 0.5 * x) * h;
      const Eigen::Vector2d f = law.evaluate(Eigen::Vector2d(v.a0 + v.a1 * u, v.b0 + v.b1 * u),
                                             Eigen::Vector2d::UnitX(), 1.0, eps)
                                    .force;
      for (int j = 0; j < 3; ++j) {
        sum(j) += 0.5 * h * std::pow(u, j) * f.x();
        sum(3 + j) += 0.5 * h * std::pow(u, j) * f.y();
      }
    }
  }
  return sum;
}

// From smooth velocities (the Gauss rule) to intervals whose speed nearly vanishes inside them
// (α and the crossing of z = 0 both small: the closed forms).
SegmentVelocity random_interval(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const double scale = std::pow(10.0, -4.0 * std::abs(d(rng)));
  const double length = 0.01;
  return {scale * d(rng),     0.3 * d(rng),  scale * d(rng),
          3.0 * d(rng) + 0.1, -0.3 * length, 0.7 * length};
}

// Including the Coulomb law's μ_f/μ_b switch inside the interval.
TEST(ForceLaw, SegmentIntegralsAreExact) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const CoulombLaw coulomb{2.0, 1.0, 1.5};
  const GranularLaw granular{0.51, 0.28, 4.06};
  for (int trial = 0; trial < 60; ++trial) {
    const SegmentVelocity v = random_interval(rng);
    const double eps = 1e-3 * (1.0 + d(rng));
    auto check = [&](const auto& law) {
      const SegmentForce exact = law.segment_force(v, eps, nullptr);
      const SegmentForce fine = integrated_pointwise(law, v, eps);
      const double tolerance[3] = {1e-8, 1e-8, 1e-8};
      for (int k = 0; k < 3; ++k) {
        const double size = (std::abs(fine(0)) + std::abs(fine(3))) * std::pow(v.ub - v.ua, k);
        EXPECT_NEAR(exact(k), fine(k), tolerance[k] * size) << law.name() << trial << " " << k;
        EXPECT_NEAR(exact(3 + k), fine(3 + k), tolerance[k] * size) << law.name() << trial;
      }
    };
    check(coulomb);
    check(granular);
  }
}

// The closed forms (speed's zeros within 1.5 lengths of the centre), the eight-point rule (within
// 4) and the four-point rule beyond, on either side of each switch.
TEST(ForceLaw, SegmentIntegralsAgreeAcrossTheRuleSwitches) {
  const GranularLaw granular{0.51, 0.28, 4.06};
  const double length = 0.01, eps = 1e-3;
  for (const double distance : {1.0, 1.45, 1.55, 2.5, 3.95, 4.05, 8.0}) {
    // α = a₁(u − u₀) and z = b₀ (Q's zeros at u₀ ± i√(b₀² + ε²)/a₁), or z = b₁(u − u₀) too (the
    // speed vanishes at u₀; zeros at u₀ ± iε/√(a₁² + c b₁²)), nearly on the real axis.
    const double a1 = 2.0, u0 = distance * length;
    for (const auto& [b0, b1] : {std::pair{1e-4, 0.0}, std::pair{-1.5 * u0, 1.5}}) {
      const SegmentVelocity v{-a1 * u0, a1, b0, b1, -0.5 * length, 0.5 * length};
      const SegmentForce exact = granular.segment_force(v, eps, nullptr);
      const SegmentForce fine = integrated_pointwise(granular, v, eps);
      for (int k = 0; k < 6; ++k) {
        // Against the segment's force (what a step in the residual is measured against); the
        // second velocity makes f_n as large as f_t.
        const double size = (std::abs(fine(0)) + std::abs(fine(3))) * std::pow(length, k % 3);
        EXPECT_NEAR(exact(k), fine(k), 1e-9 * size)
            << distance << " lengths, b1 " << b1 << ", row " << k;
      }
    }
  }
}

// Intervals for every rule, in a count that does not fill the last register of either Gauss
// queue: 39 random ones (a third near a stopping point), then, interleaved, the speed's zeros 1,
// 2.5 and 8 lengths from the centre by construction (the closed forms, the eight-point and the
// four-point rule; 3, 5 and 6 of them).
std::vector<SegmentVelocity> intervals_of_every_rule(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<SegmentVelocity> intervals;
  for (int i = 0; i < 39; ++i) {
    SegmentVelocity v = random_interval(rng);
    if (i % 3 != 0) {  // speeds far from vanishing: the four- and eight-point rules
      v.a0 = d(rng);
      v.b0 = std::pow(10.0, -2.0 * std::abs(d(rng)));
    }
    intervals.push_back(v);
  }
  const double length = 0.01;
  const int rules[14] = {0, 1, 2, 1, 2, 0, 2, 1, 2, 1, 2, 0, 1, 2};
  for (const int rule : rules) {
    const double distance = rule == 0 ? 1.0 : rule == 1 ? 2.5 : 8.0;
    intervals.push_back({-2.0 * distance * length, 2.0, 1e-4, 0.0, -0.5 * length, 0.5 * length});
  }
  return intervals;
}

// How closely a vector copy's integrals follow one interval's own, relative to the largest entry:
// the copies with fused multiply–adds round differently, and the closed forms' cancellations near
// a vanishing speed magnify that (1.01e-14 of a Jacobian's largest entry in the sanitizer build).
constexpr double kCopyRounding = 4e-14;

// Many intervals at once (several to a SIMD register, in any mix of rules, and every count up to
// all of them, so that each rule's last register is filled with every number of lanes) give each
// interval's own integral and derivatives, to rounding.
TEST(ForceLaw, SegmentForcesOfManyIntervalsAreEachIntervalsOwn) {
  const GranularLaw granular{0.51, 0.28, 4.06};
  const CoulombLaw coulomb{2.0, 1.0, 1.5};
  const std::vector<SegmentVelocity> intervals = intervals_of_every_rule(13);
  const double eps = 1e-3;
  auto check = [&](const auto& law) {
    for (int n = 1; n <= static_cast<int>(intervals.size()); ++n) {
      const auto count = static_cast<std::size_t>(n);
      std::vector<SegmentForce> forces(count), residual_only(count);
      std::vector<SegmentForceJacobian> jacobians(count);
      law.segment_forces(intervals.data(), n, eps, forces.data(), jacobians.data());
      law.segment_forces(intervals.data(), n, eps, residual_only.data(), nullptr);
      for (int i = 0; i < n; ++i) {
        SegmentForceJacobian jacobian;
        const SegmentForce own = law.segment_force(intervals[i], eps, &jacobian);
        const double size = own.cwiseAbs().maxCoeff(), slope = jacobian.cwiseAbs().maxCoeff();
        ASSERT_LE((forces[i] - own).cwiseAbs().maxCoeff(), kCopyRounding * size)
            << law.name() << " " << n << " intervals, " << i;
        ASSERT_LE((residual_only[i] - own).cwiseAbs().maxCoeff(), kCopyRounding * size)
            << law.name() << " " << n << " intervals, " << i;
        ASSERT_LE((jacobians[i] - jacobian).cwiseAbs().maxCoeff(), kCopyRounding * slope)
            << law.name() << " " << n << " intervals, " << i;
      }
    }
  };
  check(granular);
  check(coulomb);
}

// Each instruction set's copy of the lanes gives the baseline's integrals to rounding (the copies
// with fused multiply–adds differ in the last bits), for every count of intervals up to all of
// them (so that each rule's last register is filled with every number of lanes), and runs only
// where the processor has it.
TEST(ForceLaw, SegmentForcesAgreeAcrossInstructionSets) {
  const std::vector<SegmentVelocity> intervals = intervals_of_every_rule(14);
  const double eps = 1e-3;
  const LawTerm terms[3] = {{0.28, false, 1.0}, {0.28, true, 1.0}, {0.51 * 4.06, true, 17.4836}};
  auto run = [&](VectorIsa isa, int n, std::vector<SegmentForce>& forces,
                 std::vector<SegmentForceJacobian>& jacobians) {
    forces.assign(static_cast<std::size_t>(n), SegmentForce::Zero());
    jacobians.assign(static_cast<std::size_t>(n), SegmentForceJacobian::Zero());
    integrate_terms(intervals.data(), n, eps, terms, 3, forces.data(), jacobians.data(), isa);
  };
  int compared = 0;
  for (const VectorIsa isa : {VectorIsa::avx2_fma, VectorIsa::avx512}) {
    std::vector<SegmentForce> forces, baseline;
    std::vector<SegmentForceJacobian> jacobians, baseline_jacobians;
    if (!supports(isa)) {
      EXPECT_THROW(run(isa, 1, forces, jacobians), std::invalid_argument) << name(isa);
      continue;
    }
    ++compared;
    for (int n = 1; n <= static_cast<int>(intervals.size()); ++n) {
      run(VectorIsa::baseline, n, baseline, baseline_jacobians);
      run(isa, n, forces, jacobians);
      for (int i = 0; i < n; ++i) {
        const double size = baseline[i].cwiseAbs().maxCoeff();
        const double slope = baseline_jacobians[i].cwiseAbs().maxCoeff();
        ASSERT_LE((forces[i] - baseline[i]).cwiseAbs().maxCoeff(), kCopyRounding * size)
            << name(isa) << " " << n << " intervals, " << i;
        ASSERT_LE((jacobians[i] - baseline_jacobians[i]).cwiseAbs().maxCoeff(),
                  kCopyRounding * slope)
            << name(isa) << " " << n << " intervals, " << i;
      }
    }
  }
  if (compared == 0) GTEST_SKIP() << "the processor has only the baseline";
}

// The derivatives with respect to (a₀, a₁, b₀, b₁) against central differences.
TEST(ForceLaw, SegmentIntegralDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(12);
  const GranularLaw granular{0.51, 0.28, 4.06};
  const CoulombLaw coulomb{2.0, 1.0, 1.5};
  for (int trial = 0; trial < 60; ++trial) {
    const SegmentVelocity base = random_interval(rng);
    const double eps = 1e-3;
    auto check = [&](const auto& law) {
      SegmentForceJacobian jacobian;
      law.segment_force(base, eps, &jacobian);
      for (int k = 0; k < 4; ++k) {
        SegmentVelocity plus = base, minus = base;
        double* plus_p[4] = {&plus.a0, &plus.a1, &plus.b0, &plus.b1};
        double* minus_p[4] = {&minus.a0, &minus.a1, &minus.b0, &minus.b1};
        const double h = 1e-5 * std::max(1e-2, std::abs(*plus_p[k]));
        *plus_p[k] += h;
        *minus_p[k] -= h;
        const SegmentForce fd =
            (law.segment_force(plus, eps, nullptr) - law.segment_force(minus, eps, nullptr)) /
            (2 * h);
        const double size = fd.norm() + 1e-12 / h;
        EXPECT_LT((jacobian.col(k) - fd).norm(), 1e-4 * size) << law.name() << trial << " " << k;
      }
    };
    check(granular);
    check(coulomb);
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
