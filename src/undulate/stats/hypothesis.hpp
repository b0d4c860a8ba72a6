#pragma once

#include <string>
#include <vector>

namespace undulate::stats {

/// Mean, sample standard deviation (n − 1) and count of the finite values; the mean is NaN for
/// none, the standard deviation for fewer than two.
struct Summary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;
};
Summary summarize(const std::vector<double>& values);

/// A two-sided test result: statistic, degrees of freedom, p-value.
struct TestResult {
  double statistic = 0.0;
  double df = 0.0;
  double p = 1.0;
};

/// Student's two-sample t-test with pooled variance (df = n₁ + n₂ − 2).
TestResult student_t_test(const std::vector<double>& a, const std::vector<double>& b);
/// Welch's unequal-variance t-test (Welch–Satterthwaite df).
TestResult welch_t_test(const std::vector<double>& a, const std::vector<double>& b);
/// Two-sided p-value of Student's t distribution (Boost.Math).
double t_two_sided_p(double t, double df);

/// Pearson's correlation ρ of paired finite values, with t = ρ√((n − 2)/(1 − ρ²)), df = n − 2.
struct Correlation {
  int n = 0;
  double rho = 0.0;
  double p = 1.0;
};
Correlation pearson(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace undulate::stats
