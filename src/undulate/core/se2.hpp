#pragma once

#include <Eigen/Core>

namespace undulate {

/// Element of se(2): a body twist ξ = (ξx, ξy, ξθ) = g⁻¹ġ, expressed in the body frame
/// (science.md §1). Units: BL and rad per unit of the curve parameter.
struct Twist {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  static Twist from_vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  Eigen::Vector3d vector() const { return {x, y, theta}; }

  Twist operator+(const Twist& o) const { return {x + o.x, y + o.y, theta + o.theta}; }
  Twist operator-(const Twist& o) const { return {x - o.x, y - o.y, theta - o.theta}; }
  Twist operator-() const { return {-x, -y, -theta}; }
  Twist operator*(double s) const { return {x * s, y * s, theta * s}; }
};

inline Twist operator*(double s, const Twist& t) {
  return t * s;
}

/// se(2) bracket [a, b] = (a_y b_θ − a_θ b_y, a_θ b_x − a_x b_θ, 0) (science.md §1); it equals the
/// matrix commutator of the hat maps.
Twist bracket(const Twist& a, const Twist& b);

/// Rigid planar pose g = (x, y, θ) ∈ SE(2). `a_T_b` maps coordinates in frame b to frame a.
class Pose {
 public:
  Pose() = default;
  /// θ is wrapped to (−π, π].
  Pose(double x, double y, double theta);

  static Pose identity() { return {}; }
  /// Group exponential: the pose reached after unit time at constant body twist ξ.
  static Pose exp(const Twist& xi);

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }
  Eigen::Matrix2d rotation() const;
  /// Homogeneous 3×3 matrix.
  Eigen::Matrix3d matrix() const;

  /// Group logarithm, the inverse of exp for θ ∈ (−π, π].
  Twist log() const;
  Pose inverse() const;
  Pose operator*(const Pose& other) const;
  /// Acts on a point: this·p.
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;
  /// Adjoint Ad_g, with g·exp(ξ)·g⁻¹ = exp(Ad_g ξ).
  Eigen::Matrix3d adjoint() const;
  Twist adjoint(const Twist& xi) const;

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

/// Hat map ξ ↦ ξ̂ ∈ 𝔰𝔢(2) as a 3×3 matrix.
Eigen::Matrix3d hat(const Twist& xi);

/// Wraps an angle to (−π, π].
double wrap_angle(double angle);

}  // namespace undulate
