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

/// Reads `undulate analyze`'s shape.csv (columns w1, w2) and fits one cycle.
FourierGait read_measured_loop(const std::string& path, int harmonics);

/// Parses a gait SPEC: `circle:r=1[,cx=0,cy=0,direction=ccw]`,
/// `ellipse:a=6,sigma=0.5[,angle=45,cx,cy,direction=cw]`, `sinusoid:A=0.8,psi=90`,
/// `fourier:c0=x;y,a1=x;y,b1=x;y,...`, `file:PATH[,harmonics=3]`. Angles in degrees.
/// InputError naming the SPEC and the field for bad input.
FourierGait parse_gait(const std::string& spec);

/// The SPEC with field `key` set to `value` (replaced, or appended when absent), for sweeps.
std::string with_gait_field(const std::string& spec, const std::string& key,
                            const std::string& value);

}  // namespace undulate::mechanics
