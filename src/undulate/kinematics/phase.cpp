#include "undulate/kinematics/phase.hpp"

#include <cmath>
#include <numbers>

#include <unsupported/Eigen/FFT>

namespace undulate::kinematics {

std::vector<std::complex<double>> analytic_signal(const Eigen::VectorXd& signal) {
  const auto n = static_cast<int>(signal.size());
  std::vector<std::complex<double>> out(static_cast<std::size_t>(n));
  if (n < 4) return out;
  // Remove the least-squares line.
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, n - 1.0);
  const double t_mean = t.mean(), x_mean = signal.mean();
  const double slope = (t.array() - t_mean).matrix().dot((signal.array() - x_mean).matrix()) /
                       (t.array() - t_mean).square().sum();
  const Eigen::VectorXd x = signal.array() - x_mean - slope * (t.array() - t_mean);
  const int pad = n / 4;
  const int m = n + 2 * pad;
  std::vector<std::complex<double>> extended(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    int j = i - pad;
    if (j < 0) j = -j;
    if (j >= n) j = 2 * (n - 1) - j;
    extended[static_cast<std::size_t>(i)] = x(std::clamp(j, 0, n - 1));
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, extended);
  for (int k = 0; k < m; ++k) {
    const bool nyquist = m % 2 == 0 && k == m / 2;
    if (k == 0 || nyquist) continue;
    spectrum[static_cast<std::size_t>(k)] *= k < (m + 1) / 2 ? 2.0 : 0.0;
  }
  std::vector<std::complex<double>> analytic;
  fft.inv(analytic, spectrum);
  for (int i = 0; i < n; ++i)
    out[static_cast<std::size_t>(i)] = analytic[static_cast<std::size_t>(i + pad)];
  return out;
}

Eigen::VectorXd instantaneous_phase(const Eigen::VectorXd& signal) {
  const auto z = analytic_signal(signal);
  Eigen::VectorXd phase(static_cast<Eigen::Index>(z.size()));
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double a = std::arg(z[i]);
    const auto k = static_cast<Eigen::Index>(i);
    phase(k) = i == 0 ? a : phase(k - 1) + std::remainder(a - phase(k - 1), 2.0 * std::numbers::pi);
  }
  return phase;
}

Eigen::VectorXd instantaneous_frequency(const Eigen::VectorXd& phase, double fps) {
  const auto n = phase.size();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  if (n < 2) return f;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index a = std::max<Eigen::Index>(i - 1, 0),
                       b = std::min<Eigen::Index>(i + 1, n - 1);
    f(i) = (phase(b) - phase(a)) / static_cast<double>(b - a) * fps / (2.0 * std::numbers::pi);
  }
  return f;
}

double rayleigh_p_value(int n, double resultant_length) {
  if (n < 2) return 1.0;
  const double nd = n;
  const double rn = resultant_length * nd;
  const double p =
      std::exp(std::sqrt(1.0 + 4.0 * nd + 4.0 * (nd * nd - rn * rn)) - (1.0 + 2.0 * nd));
  return std::clamp(p, 0.0, 1.0);
}

CircularSummary circular_summary(const std::vector<double>& angles) {
  CircularSummary out;
  out.n = static_cast<int>(angles.size());
  if (angles.empty()) return out;
  double c = 0.0, s = 0.0;
  for (double a : angles) {
    c += std::cos(a);
    s += std::sin(a);
  }
  c /= out.n;
  s /= out.n;
  out.resultant_length = std::hypot(c, s);
  out.mean = std::atan2(s, c);
  out.standard_deviation = out.resultant_length > 0
                               ? std::sqrt(-2.0 * std::log(out.resultant_length))
                               : std::numeric_limits<double>::infinity();
  out.rayleigh_z = out.n * out.resultant_length * out.resultant_length;
  out.rayleigh_p = rayleigh_p_value(out.n, out.resultant_length);
  return out;
}

}  // namespace undulate::kinematics
