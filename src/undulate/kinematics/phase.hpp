#pragma once

#include <complex>
#include <vector>

#include <Eigen/Core>

namespace undulate::kinematics {

/// Analytic signal x + i·H[x] by FFT (any length, mixed radix). Edge handling: the linear trend is
/// removed and the signal is extended by even reflection of a quarter of its length at each end
/// before the transform; the extension is discarded afterwards.
std::vector<std::complex<double>> analytic_signal(const Eigen::VectorXd& signal);

/// Unwrapped instantaneous phase (rad) of the analytic signal.
Eigen::VectorXd instantaneous_phase(const Eigen::VectorXd& signal);

/// Instantaneous frequency in Hz from an unwrapped phase (central differences).
Eigen::VectorXd instantaneous_frequency(const Eigen::VectorXd& phase, double fps);

/// Circular statistics of angles (rad): mean direction, resultant length R, circular s.d.
/// √(−2 ln R), and the Rayleigh test of uniformity (Z = nR², p by Zar's 1999 approximation).
struct CircularSummary {
  int n = 0;
  double mean = 0.0;
  double resultant_length = 0.0;
  double standard_deviation = 0.0;
  double rayleigh_z = 0.0;
  double rayleigh_p = 1.0;
};
CircularSummary circular_summary(const std::vector<double>& angles);

/// Rayleigh p-value for n angles with resultant length R.
double rayleigh_p_value(int n, double resultant_length);

}  // namespace undulate::kinematics
