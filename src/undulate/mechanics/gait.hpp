#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace undulate::mechanics {

/// A closed gait loop r(φ) = c₀ + Σ_k (a_k cos kφ + b_k sin kφ), φ ∈ [0, 2π) (science.md §5).
/// Circles, ellipses and the robot sinusoid are first-order series; measured loops are fitted.
class FourierGait {
 public:
  FourierGait(Eigen::VectorXd offset, Eigen::MatrixXd cosine, Eigen::MatrixXd sine,
              std::string description);

  int shape_dim() const { return static_cast<int>(offset_.size()); }
  int harmonics() const { return static_cast<int>(cosine_.cols()); }
  const Eigen::VectorXd& offset() const { return offset_; }
  const std::string& description() const { return description_; }

  Eigen::VectorXd shape(double phi) const;
  /// dr/dφ.
  Eigen::VectorXd velocity(double phi) const;
  /// The same loop traversed the other way, r(−φ).
  FourierGait reversed() const;
  /// Signed enclosed area ½∮(r₁ dr₂ − r₂ dr₁) for 2-D loops: > 0 counter-clockwise.
  double signed_area() const;

 private:
  Eigen::VectorXd offset_;
  Eigen::MatrixXd cosine_;  // m × K, column k−1 multiplies cos kφ
  Eigen::MatrixXd sine_;
  std::string description_;
};

/// Ellipse with semi-major axis `amplitude` along `angle_deg` (from the r₁ axis), semi-minor
/// σ·amplitude, traversed counter-clockwise unless `clockwise`. σ = 1 is a circle, σ = 0 a segment.
FourierGait ellipse_gait(const Eigen::Vector2d& centre, double amplitude, double flatness,
                         double angle_deg, bool clockwise,
                         const std::string& description = "ellipse");

/// The robot's gait (paper "Robophysical experiments"): α₁ = A sin φ, α₂ = A sin(φ + ψ).
FourierGait sinusoid_gait(double amplitude, double phase_lag_deg,
                          const std::string& description = "sinusoid");

/// Least-squares Fourier fit of a measured loop: `samples` is m × T, one shape per frame, each
/// frame's phase taken from the unwrapped angle about the loop's centre; several cycles are
/// averaged into one. InputError when the samples wind less than once around their centre.
FourierGait fit_measured_loop(const Eigen::MatrixXd& samples, int harmonics,
                              const std::string& description);

}  // namespace undulate::mechanics
