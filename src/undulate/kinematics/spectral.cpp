#include "undulate/kinematics/spectral.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace undulate::kinematics {

double dominant_frequency(const Eigen::VectorXd& signal) {
  const auto n = static_cast<int>(signal.size());
  if (n < 4) return 0.0;
  const double mean = signal.mean();
  std::vector<double> windowed(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / (n - 1));
    windowed[static_cast<std::size_t>(i)] = (signal(i) - mean) * hann;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, windowed);
  int best = 1;
  double best_power = -1.0;
  std::vector<double> power(static_cast<std::size_t>(n / 2 + 1));
  for (int k = 0; k <= n / 2; ++k) {
    power[static_cast<std::size_t>(k)] = std::norm(spectrum[static_cast<std::size_t>(k)]);
    if (k >= 1 && power[static_cast<std::size_t>(k)] > best_power) {
      best_power = power[static_cast<std::size_t>(k)];
      best = k;
    }
  }
  if (best_power <= 0.0) return 0.0;
  double offset = 0.0;
  if (best > 1 && best < n / 2) {
    const double a = std::log(power[static_cast<std::size_t>(best - 1)] + 1e-300);
    const double b = std::log(power[static_cast<std::size_t>(best)] + 1e-300);
    const double c = std::log(power[static_cast<std::size_t>(best + 1)] + 1e-300);
    const double denominator = a - 2.0 * b + c;
    if (denominator < 0.0) offset = 0.5 * (a - c) / denominator;
  }
  return (best + offset) / n;
}

Eigen::VectorXd lowpass(const Eigen::VectorXd& signal, double cutoff, double* kept_noise) {
  const auto n = static_cast<int>(signal.size());
  if (n < 4 || cutoff >= 0.5) {
    if (kept_noise != nullptr) *kept_noise = 1.0;
    return signal;
  }
  // Mirror to length 2n (even extension) so the periodic FFT sees no jump at the ends.
  std::vector<double> extended(static_cast<std::size_t>(2 * n));
  for (int i = 0; i < n; ++i) {
    extended[static_cast<std::size_t>(i)] = signal(i);
    extended[static_cast<std::size_t>(2 * n - 1 - i)] = signal(i);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, extended);
  const int m = 2 * n;
  double kept = 0.0;
  for (int k = 0; k < m; ++k) {
    const double f = std::min(k, m - k) / static_cast<double>(m);
    double gain = 1.0;
    if (f > 1.25 * cutoff) {
      gain = 0.0;
    } else if (f > cutoff) {
      gain = 0.5 + 0.5 * std::cos(std::numbers::pi * (f - cutoff) / (0.25 * cutoff));
    }
    spectrum[static_cast<std::size_t>(k)] *= gain;
    kept += gain * gain;
  }
  std::vector<double> filtered;
  fft.inv(filtered, spectrum);
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out(i) = filtered[static_cast<std::size_t>(i)];
  if (kept_noise != nullptr) *kept_noise = kept / m;
  return out;
}

}  // namespace undulate::kinematics
