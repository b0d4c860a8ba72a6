#include "undulate/stats/hypothesis.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::stats {
namespace {

TEST(TDistribution, PaperSubstrateComparison) {
  // Paper: U. scoparia t = 2.94, df = 11, p = 0.013; S. olivaceus t = 2.43, df = 9, p = 0.038.
  EXPECT_NEAR(t_two_sided_p(2.94, 11), 0.013, 0.0005);
  EXPECT_NEAR(t_two_sided_p(2.43, 9), 0.038, 0.0005);
  // Textbook critical value: t(0.975, 10) = 2.228 gives p = 0.05.
  EXPECT_NEAR(t_two_sided_p(2.228, 10), 0.05, 1e-4);
}

// Reference values computed independently: statistics by hand from the sums, p-values by direct
// numerical integration of Student's t density (midpoint rule, 2·10⁵ steps).
const std::vector<double> kA = {5.1, 4.9, 6.2, 5.7, 6.0, 5.5};
const std::vector<double> kB = {4.1, 4.5, 4.0, 5.2, 4.4};

TEST(TTests, StudentAndWelchAgainstHandComputedValues) {
  // means 5.56667, 4.44; variances 0.254667, 0.223; pooled 0.240593.
  const TestResult s = student_t_test(kA, kB);
  EXPECT_NEAR(s.df, 9.0, 1e-12);
  EXPECT_NEAR(s.statistic, 3.793312, 1e-5);
  EXPECT_NEAR(s.p, 0.0042609, 1e-6);
  const TestResult w = welch_t_test(kA, kB);
  EXPECT_NEAR(w.statistic, 3.818782, 1e-5);
  EXPECT_NEAR(w.df, 8.834852, 1e-5);
  EXPECT_NEAR(w.p, 0.0042399, 1e-6);
  EXPECT_THROW(student_t_test({1.0}, kB), InputError);
}

TEST(Summary, NoValuesHaveNoMeanAndOneHasNoSpread) {
  const Summary none = summarize({std::nan("")});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.sd));
  const Summary one = summarize({std::nan(""), 2.5});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 2.5);
  EXPECT_TRUE(std::isnan(one.sd));
}

TEST(Pearson, PerfectAndTextbookCorrelations) {
  const Correlation perfect = pearson({1, 2, 3, 4}, {2, 4, 6, 8});
  EXPECT_NEAR(perfect.rho, 1.0, 1e-12);
  EXPECT_NEAR(perfect.p, 0.0, 1e-12);
  // x = 1..6, y = (2, 1, 4, 3, 6, 5): ρ = 29/35, t = 2.95980 at df 4, p = 0.0415627.
  const Correlation c = pearson({1, 2, 3, 4, 5, 6}, {2, 1, 4, 3, 6, 5});
  EXPECT_NEAR(c.rho, 29.0 / 35.0, 1e-12);
  EXPECT_NEAR(c.p, 0.0415627, 1e-6);
  EXPECT_THROW(pearson({1, 1, 1}, {1, 2, 3}), InputError);
  // Values one unit in the last place apart (one number computed two ways): their rounding is
  // perfectly anti-correlated here, which had given ρ = −1 and p = 0.
  const double v = 0.25634877352325475, w = 1.4884144995383175;
  const double v1 = std::nextafter(v, 1.0), w1 = std::nextafter(w, 0.0);
  EXPECT_THROW(pearson({v, v1, v}, {w, w1, w}), InputError);
  EXPECT_THROW(pearson({1, 2, 3}, {w, w1, w}), InputError);
}

}  // namespace
}  // namespace undulate::stats
