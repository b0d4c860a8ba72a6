#include "undulate/stats/hypothesis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

#include "undulate/core/error.hpp"

namespace undulate::stats {
namespace {

std::vector<double> finite(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

}  // namespace

Summary summarize(const std::vector<double>& values) {
  const auto v = finite(values);
  Summary s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {  // no mean and no spread, rather than a mean of 0
    s.mean = s.sd = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : std::numeric_limits<double>::quiet_NaN();
  return s;
}

double t_two_sided_p(double t, double df) {
  if (!(df > 0) || !std::isfinite(t)) return std::numeric_limits<double>::quiet_NaN();
  const boost::math::students_t distribution(df);
  return 2.0 * boost::math::cdf(boost::math::complement(distribution, std::abs(t)));
}

TestResult student_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  const Summary x = summarize(a), y = summarize(b);
  if (x.n < 2 || y.n < 2) throw InputError("a t-test needs at least 2 values in each group");
  TestResult r;
  r.df = x.n + y.n - 2.0;
  const double pooled = ((x.n - 1) * x.sd * x.sd + (y.n - 1) * y.sd * y.sd) / r.df;
  r.statistic = (x.mean - y.mean) / std::sqrt(pooled * (1.0 / x.n + 1.0 / y.n));
  r.p = t_two_sided_p(r.statistic, r.df);
  return r;
}

TestResult welch_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  const Summary x = summarize(a), y = summarize(b);
  if (x.n < 2 || y.n < 2) throw InputError("a t-test needs at least 2 values in each group");
  const double vx = x.sd * x.sd / x.n, vy = y.sd * y.sd / y.n;
  TestResult r;
  r.statistic = (x.mean - y.mean) / std::sqrt(vx + vy);
  r.df = (vx + vy) * (vx + vy) / (vx * vx / (x.n - 1) + vy * vy / (y.n - 1));
  r.p = t_two_sided_p(r.statistic, r.df);
  return r;
}

Correlation pearson(const std::vector<double>& x, const std::vector<double>& y) {
  UNDULATE_ASSERT(x.size() == y.size(), "paired samples differ in length");
  std::vector<double> a, b;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  }
  Correlation c;
  c.n = static_cast<int>(a.size());
  if (c.n < 3) throw InputError("a correlation needs at least 3 complete pairs");
  const Summary sa = summarize(a), sb = summarize(b);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (int i = 0; i < c.n; ++i) {
    sxy += (a[static_cast<std::size_t>(i)] - sa.mean) * (b[static_cast<std::size_t>(i)] - sb.mean);
    sxx += (a[static_cast<std::size_t>(i)] - sa.mean) * (a[static_cast<std::size_t>(i)] - sa.mean);
    syy += (b[static_cast<std::size_t>(i)] - sb.mean) * (b[static_cast<std::size_t>(i)] - sb.mean);
  }
  // Values equal but for rounding (a mean of copies of one value is off by an ulp) do not vary:
  // their "correlation" would be that of the rounding, ±1.
  auto varies = [](const std::vector<double>& v, double ss) {
    const auto [low, high] = std::minmax_element(v.begin(), v.end());
    const double scale = std::max(std::abs(*low), std::abs(*high));
    return ss > 0.0 && *high - *low > 1e-12 * scale;
  };
  if (!varies(a, sxx) || !varies(b, syy)) {
    throw InputError("a correlation needs values that vary (beyond 1e-12 of their size)");
  }
  c.rho = sxy / std::sqrt(sxx * syy);
  const double df = c.n - 2.0;
  c.p = std::abs(c.rho) >= 1.0 ? 0.0
                               : t_two_sided_p(c.rho * std::sqrt(df / (1.0 - c.rho * c.rho)), df);
  return c;
}

}  // namespace undulate::stats
