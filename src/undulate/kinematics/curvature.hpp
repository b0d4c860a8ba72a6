#pragma once

#include <string>

#include <Eigen/Core>

namespace undulate::kinematics {

/// One frame's midline: points head (s = 0) to tail (s = 1) in the world frame (y up), with
/// normalised arc positions from the cumulative chord length.
struct Midline {
  Eigen::Matrix2Xd points;
  Eigen::VectorXd s;
  /// Polyline length in the input's units.
  double chord_length = 0.0;
};

/// Builds a midline from ordered points (at least 2, no NaN).
Midline make_midline(const Eigen::Matrix2Xd& points);

/// Natural cubic smoothing spline (Reinsch): minimises Σ(y_i − f(s_i))² + λ∫f''² over s.
/// std::invalid_argument unless the knots s are finite and strictly increasing (two or more),
/// y as many finite values and λ finite and ≥ 0.
class SmoothingSpline {
 public:
  SmoothingSpline(const Eigen::VectorXd& s, const Eigen::VectorXd& y, double lambda);
  double value(double s) const;
  double first(double s) const;
  /// The first derivative at each of `ascending` (sorted, in one pass over the knots).
  Eigen::VectorXd first(const Eigen::VectorXd& ascending) const;
  double second(double s) const;

 private:
  int interval(double s) const;
  double first_in(int interval, double s) const;
  Eigen::VectorXd s_;
  Eigen::VectorXd g_;  // fitted values at the knots
  Eigen::VectorXd m_;  // second derivatives at the knots (0 at both ends)
};

enum class CurvatureEstimator {
  /// Smoothing splines x(s), y(s) through the points, κ = (x'y'' − y'x'')/|r'|³ (the default).
  spline,
  /// Nguyen & Debled-Rennesson 2007: the circle through each point and the far ends of the
  /// maximal blurred segments of width ν on either side of it.
  blurred_segment,
};
CurvatureEstimator parse_curvature_estimator(const std::string& name);
const char* name(CurvatureEstimator estimator);

struct CurvatureOptions {
  CurvatureEstimator estimator = CurvatureEstimator::spline;
  /// λ of the smoothing spline, for positions in BL and s ∈ [0, 1].
  double spline_smoothing = 3e-4;
  /// Width ν of the blurred segments, in BL.
  double segment_width = 0.01;
  /// Resampling density of the blurred-segment estimator.
  int dense_samples = 120;
};

/// Signed curvature κ(s) in BL⁻¹ (science.md §1 sign) at the arc positions `grid`, with the body
/// length taken as the smoothed midline's length (returned in `length`, input units).
Eigen::VectorXd midline_curvature(const Midline& midline, const Eigen::VectorXd& grid,
                                  const CurvatureOptions& options, double* length = nullptr);

}  // namespace undulate::kinematics
