#pragma once

#include <Eigen/Core>

namespace undulate::kinematics {

/// Dominant frequency of a uniformly sampled signal, in cycles per sample: the peak of the
/// Hann-windowed periodogram (mean removed), refined by parabolic interpolation of the log power.
/// Works for any length (mixed-radix FFT). Returns 0 for a constant signal.
double dominant_frequency(const Eigen::VectorXd& signal);

/// Zero-phase low-pass filter: removes Fourier components above `cutoff` cycles per sample, with a
/// raised-cosine roll-off over [cutoff, 1.25·cutoff]. The signal is mirrored first so the ends do
/// not wrap into each other. Also returns the fraction of white-noise power the filter keeps.
Eigen::VectorXd lowpass(const Eigen::VectorXd& signal, double cutoff, double* kept_noise = nullptr);

}  // namespace undulate::kinematics
