#include "undulate/core/se2.hpp"

#include <cmath>
#include <numbers>

namespace undulate {
namespace {

// Below this |θ| the closed forms lose digits to cancellation and the Taylor series are used.
constexpr double kSmallAngle = 1e-4;

// sin θ / θ
double sinc(double t) {
  if (std::abs(t) < kSmallAngle) return 1.0 - t * t / 6.0 + t * t * t * t / 120.0;
  return std::sin(t) / t;
}

// (1 − cos θ) / θ
double cosc(double t) {
  if (std::abs(t) < kSmallAngle) return t / 2.0 - t * t * t / 24.0 + t * t * t * t * t / 720.0;
  return (1.0 - std::cos(t)) / t;
}

// (θ/2)·cot(θ/2)
double half_cot(double t) {
  if (std::abs(t) < kSmallAngle) return 1.0 - t * t / 12.0 - t * t * t * t / 720.0;
  const double h = t / 2.0;
  return h * std::cos(h) / std::sin(h);
}

}  // namespace

double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

Twist bracket(const Twist& a, const Twist& b) {
  return {a.y * b.theta - a.theta * b.y, a.theta * b.x - a.x * b.theta, 0.0};
}

Eigen::Matrix3d hat(const Twist& xi) {
  Eigen::Matrix3d m;
  m << 0.0, -xi.theta, xi.x, xi.theta, 0.0, xi.y, 0.0, 0.0, 0.0;
  return m;
}

Pose::Pose(double x, double y, double theta) : x_(x), y_(y), theta_(wrap_angle(theta)) {}

Pose Pose::exp(const Twist& xi) {
  const double a = sinc(xi.theta);
  const double b = cosc(xi.theta);
  return {a * xi.x - b * xi.y, b * xi.x + a * xi.y, xi.theta};
}

Twist Pose::log() const {
  const double a = half_cot(theta_);
  const double h = theta_ / 2.0;
  return {a * x_ + h * y_, -h * x_ + a * y_, theta_};
}

Eigen::Matrix2d Pose::rotation() const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Eigen::Matrix3d Pose::matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = rotation();
  m(0, 2) = x_;
  m(1, 2) = y_;
  return m;
}

Pose Pose::inverse() const {
  const double c = std::cos(theta_);
  const double s = std::sin(theta_);
  return {-(c * x_ + s * y_), s * x_ - c * y_, -theta_};
}

Pose Pose::operator*(const Pose& other) const {
  const Eigen::Vector2d t = (*this) * other.translation();
  return {t.x(), t.y(), theta_ + other.theta_};
}

Eigen::Vector2d Pose::operator*(const Eigen::Vector2d& point) const {
  return rotation() * point + translation();
}

Eigen::Matrix3d Pose::adjoint() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = rotation();
  m(0, 2) = y_;
  m(1, 2) = -x_;
  return m;
}

Twist Pose::adjoint(const Twist& xi) const {
  return Twist::from_vector(adjoint() * xi.vector());
}

}  // namespace undulate
