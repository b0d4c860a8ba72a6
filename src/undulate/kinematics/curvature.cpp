#include "undulate/kinematics/curvature.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "undulate/core/error.hpp"

namespace undulate::kinematics {

Midline make_midline(const Eigen::Matrix2Xd& points) {
  UNDULATE_ASSERT(points.cols() >= 2, "a midline needs two points");
  Midline m;
  m.points = points;
  m.s.resize(points.cols());
  m.s(0) = 0.0;
  for (Eigen::Index i = 1; i < points.cols(); ++i) {
    const Eigen::Vector2d chord = points.col(i) - points.col(i - 1);
    double length = chord.norm();
    // Beyond 1e154 the squares overflow: the length itself may still be a double.
    if (std::isinf(length)) length = std::hypot(chord.x(), chord.y());
    m.s(i) = m.s(i - 1) + length;
  }
  m.chord_length = m.s(points.cols() - 1);
  if (m.chord_length > 0.0) m.s /= m.chord_length;
  return m;
}

SmoothingSpline::SmoothingSpline(const Eigen::VectorXd& s, const Eigen::VectorXd& y, double lambda)
    : s_(s), g_(y), m_(Eigen::VectorXd::Zero(s.size())) {
  const auto n = s.size();
  if (n < 2 || y.size() != n || !s.allFinite() || !y.allFinite() || !std::isfinite(lambda) ||
      lambda < 0.0) {
    throw std::invalid_argument(
        "SmoothingSpline needs two or more finite knots with as many finite values and a "
        "finite smoothing lambda >= 0");
  }
  for (Eigen::Index i = 1; i < n; ++i) {
    if (!(s(i) > s(i - 1))) {
      throw std::invalid_argument("SmoothingSpline needs strictly increasing knots, got s[" +
                                  std::to_string(i) + "] = " + format_number(s(i)) + " after " +
                                  format_number(s(i - 1)));
    }
  }
  if (n < 3) return;
  // Reinsch: (R + λ QᵀQ) γ = Qᵀy, g = y − λQγ; γ are the interior second derivatives. Q (n × n−2)
  // has three entries per column and R is tridiagonal, so the system is pentadiagonal: its
  // diagonal and two lower bands are assembled directly and factored as LDLᵀ, L unit lower
  // triangular with two bands, in place.
  const auto m = n - 2;
  const Eigen::VectorXd h = s.tail(n - 1) - s.head(n - 1);
  const Eigen::VectorXd inverse = h.cwiseInverse();
  // Q's column j: rows j, j + 1, j + 2.
  const auto q = [&inverse](Eigen::Index j) {
    return Eigen::Vector3d(inverse(j), -inverse(j) - inverse(j + 1), inverse(j + 1));
  };
  // Row j: the diagonal (then D), the first and the second lower band (then L's).
  Eigen::Matrix3Xd band = Eigen::Matrix3Xd::Zero(3, m);
  Eigen::VectorXd gamma(m);  // the right-hand side Qᵀy, then the solution
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Vector3d column = q(j);
    gamma(j) = column.dot(y.segment<3>(j));
    band(0, j) = (h(j) + h(j + 1)) / 3.0 + lambda * column.squaredNorm();
    if (j + 1 < m) {
      band(1, j) = h(j + 1) / 6.0 + lambda * column.tail<2>().dot(q(j + 1).head<2>());
    }
    if (j + 2 < m) band(2, j) = lambda * column(2) * q(j + 2)(0);
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    double d = band(0, j);
    double first = band(1, j);  // A(j + 1, j) − L(j + 1, j − 1) L(j, j − 1) D(j − 1)
    if (j >= 1) {
      d -= band(1, j - 1) * band(1, j - 1) * band(0, j - 1);
      first -= band(2, j - 1) * band(1, j - 1) * band(0, j - 1);
    }
    if (j >= 2) d -= band(2, j - 2) * band(2, j - 2) * band(0, j - 2);
    UNDULATE_ASSERT(d > 0.0, "the smoothing spline's system is not positive definite");
    band(0, j) = d;
    band(1, j) = first / d;
    band(2, j) /= d;
  }
  for (Eigen::Index j = 0; j < m; ++j) {  // L z = Qᵀy
    if (j >= 1) gamma(j) -= band(1, j - 1) * gamma(j - 1);
    if (j >= 2) gamma(j) -= band(2, j - 2) * gamma(j - 2);
  }
  for (Eigen::Index j = m - 1; j >= 0; --j) {  // D Lᵀ γ = z
    gamma(j) /= band(0, j);
    if (j + 1 < m) gamma(j) -= band(1, j) * gamma(j + 1);
    if (j + 2 < m) gamma(j) -= band(2, j) * gamma(j + 2);
  }
  for (Eigen::Index j = 0; j < m; ++j) g_.segment<3>(j) -= lambda * gamma(j) * q(j);
  m_.segment(1, m) = gamma;
}

int SmoothingSpline::interval(double s) const {
  const auto n = static_cast<int>(s_.size());
  const auto it = std::upper_bound(s_.data(), s_.data() + n, s);
  return std::clamp(static_cast<int>(it - s_.data()) - 1, 0, n - 2);
}

double SmoothingSpline::value(double s) const {
  const int i = interval(s);
  const double h = s_(i + 1) - s_(i);
  const double a = s_(i + 1) - s;
  const double b = s - s_(i);
  return m_(i) * a * a * a / (6 * h) + m_(i + 1) * b * b * b / (6 * h) +
         (g_(i) / h - m_(i) * h / 6) * a + (g_(i + 1) / h - m_(i + 1) * h / 6) * b;
}

double SmoothingSpline::first(double s) const {
  return first_in(interval(s), s);
}

Eigen::VectorXd SmoothingSpline::first(const Eigen::VectorXd& ascending) const {
  Eigen::VectorXd out(ascending.size());
  // interval(s) for each s in turn: the last knot at or before s (the first to the last but one).
  const auto last = static_cast<int>(s_.size()) - 2;
  int i = 0;
  for (Eigen::Index k = 0; k < ascending.size(); ++k) {
    while (i < last && s_(i + 1) <= ascending(k)) ++i;
    out(k) = first_in(i, ascending(k));
  }
  return out;
}

double SmoothingSpline::first_in(int i, double s) const {
  const double h = s_(i + 1) - s_(i);
  const double a = s_(i + 1) - s;
  const double b = s - s_(i);
  return -m_(i) * a * a / (2 * h) + m_(i + 1) * b * b / (2 * h) - (g_(i) / h - m_(i) * h / 6) +
         (g_(i + 1) / h - m_(i + 1) * h / 6);
}

double SmoothingSpline::second(double s) const {
  const int i = interval(s);
  const double h = s_(i + 1) - s_(i);
  return (m_(i) * (s_(i + 1) - s) + m_(i + 1) * (s - s_(i))) / h;
}

CurvatureEstimator parse_curvature_estimator(const std::string& name) {
  return name == "blurred-segment" ? CurvatureEstimator::blurred_segment
                                   : CurvatureEstimator::spline;
}

const char* name(CurvatureEstimator estimator) {
  return estimator == CurvatureEstimator::spline ? "spline" : "blurred-segment";
}

namespace {

// Smoothing spline through the chord tangent angles (unwrapped) at chord midpoints; κ = dθ/ds.
// One differentiation fewer than splining positions, and no zero-curvature end condition.
Eigen::VectorXd spline_curvature(const Midline& midline, const Eigen::VectorXd& grid, double lambda,
                                 double* length) {
  const auto chords = midline.points.cols() - 1;
  Eigen::VectorXd s(chords), theta(chords);
  for (Eigen::Index c = 0; c < chords; ++c) {
    const Eigen::Vector2d d = midline.points.col(c) - midline.points.col(c + 1);
    double a = std::atan2(d.y(), d.x());
    if (c > 0) a = theta(c - 1) + std::remainder(a - theta(c - 1), 2.0 * M_PI);
    theta(c) = a;
    s(c) = 0.5 * (midline.s(c) + midline.s(c + 1));
  }
  if (length != nullptr) *length = midline.chord_length;
  if (chords < 2) return Eigen::VectorXd::Zero(grid.size());
  return SmoothingSpline(s, theta, lambda).first(grid);
}

// Thickness of points [from, to] measured across the chord from..to.
double thickness(const Eigen::Matrix2Xd& p, int from, int to) {
  const Eigen::Vector2d direction = p.col(to) - p.col(from);
  const double norm = direction.norm();
  if (norm == 0.0) return 0.0;
  const Eigen::Vector2d normal(-direction.y() / norm, direction.x() / norm);
  double low = 0.0, high = 0.0;
  for (int i = from + 1; i < to; ++i) {
    const double d = normal.dot(p.col(i) - p.col(from));
    low = std::min(low, d);
    high = std::max(high, d);
  }
  return high - low;
}

Eigen::VectorXd blurred_segment_curvature(const Midline& midline, const Eigen::VectorXd& grid,
                                          const CurvatureOptions& options, double* length) {
  const int n = std::max(options.dense_samples, 10);
  const double scale = midline.chord_length;
  Eigen::Matrix2Xd dense(2, n);
  Eigen::VectorXd s_dense(n);
  for (int k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / (n - 1);
    s_dense(k) = s;
    const auto* it = std::upper_bound(midline.s.data(), midline.s.data() + midline.s.size(), s);
    const int i = std::clamp(static_cast<int>(it - midline.s.data()) - 1, 0,
                             static_cast<int>(midline.s.size()) - 2);
    const double span = midline.s(i + 1) - midline.s(i);
    const double t = span > 0 ? (s - midline.s(i)) / span : 0.0;
    dense.col(k) = ((1 - t) * midline.points.col(i) + t * midline.points.col(i + 1)) / scale;
  }
  if (length != nullptr) *length = scale;
  Eigen::VectorXd kappa_dense(n);
  for (int i = 0; i < n; ++i) {
    int forward = std::min(i + 1, n - 1);
    while (forward + 1 < n && thickness(dense, i, forward + 1) <= options.segment_width) ++forward;
    int backward = std::max(i - 1, 0);
    while (backward - 1 >= 0 && thickness(dense, backward - 1, i) <= options.segment_width)
      --backward;
    const Eigen::Vector2d a = dense.col(i) - dense.col(backward);
    const Eigen::Vector2d b = dense.col(forward) - dense.col(i);
    const Eigen::Vector2d c = dense.col(forward) - dense.col(backward);
    const double denominator = a.norm() * b.norm() * c.norm();
    kappa_dense(i) = denominator > 0 ? 2.0 * (a.x() * b.y() - a.y() * b.x()) / denominator : 0.0;
  }
  Eigen::VectorXd kappa(grid.size());
  for (Eigen::Index k = 0; k < grid.size(); ++k) {
    const double position = grid(k) * (n - 1);
    const int i = std::clamp(static_cast<int>(position), 0, n - 2);
    const double t = position - i;
    kappa(k) = (1 - t) * kappa_dense(i) + t * kappa_dense(i + 1);
  }
  return kappa;
}

}  // namespace

Eigen::VectorXd midline_curvature(const Midline& midline, const Eigen::VectorXd& grid,
                                  const CurvatureOptions& options, double* length) {
  if (options.estimator == CurvatureEstimator::spline) {
    return spline_curvature(midline, grid, options.spline_smoothing, length);
  }
  return blurred_segment_curvature(midline, grid, options, length);
}

}  // namespace undulate::kinematics
