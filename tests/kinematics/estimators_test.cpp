#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "undulate/kinematics/clean.hpp"
#include "undulate/kinematics/curvature.hpp"
#include "undulate/kinematics/spectral.hpp"
#include "undulate/kinematics/wave.hpp"

namespace undulate::kinematics {
namespace {

// An arc of a circle of radius R (in BL units of a 1-BL body), traced counter-clockwise.
Midline arc(double radius, int points) {
  Eigen::Matrix2Xd p(2, points);
  for (int i = 0; i < points; ++i) {
    const double angle = static_cast<double>(i) / (points - 1) / radius;
    p.col(i) = radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  return make_midline(p);
}

TEST(Curvature, BothEstimatorsGiveOneOverROnACircle) {
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(11, 0.05, 0.95);
  for (double radius : {0.5, 1.0, 2.0}) {
    const Midline m = arc(radius, 201);
    for (CurvatureEstimator e : {CurvatureEstimator::spline, CurvatureEstimator::blurred_segment}) {
      CurvatureOptions options;
      options.estimator = e;
      options.dense_samples = 200;
      options.segment_width = 0.002;
      // A 1-BL body: κ in BL⁻¹ equals 1/R; counter-clockwise is positive.
      const Eigen::VectorXd k = midline_curvature(m, grid, options);
      for (Eigen::Index i = 0; i < k.size(); ++i) {
        EXPECT_NEAR(k(i), 1.0 / radius, 0.02 / radius) << name(e) << " R=" << radius;
      }
    }
  }
  // Reversing the trace reverses the sign.
  Midline m = arc(1.0, 101);
  m.points = m.points.rowwise().reverse().eval();
  m = make_midline(m.points);
  EXPECT_LT(midline_curvature(m, grid, {})(5), 0.0);
}

TEST(SmoothingSpline, InterpolatesWhenLambdaIsTinyAndFitsALineWhenHuge) {
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(9, 0.0, 1.0);
  const Eigen::VectorXd y = (s.array() * 3.0).sin().matrix();
  const SmoothingSpline exact(s, y, 1e-12);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(exact.value(s(i)), y(i), 1e-9);
  const SmoothingSpline line(s, y, 1e9);
  EXPECT_NEAR(line.second(0.3), 0.0, 1e-6);
  // Derivatives agree with finite differences.
  const double h = 1e-6;
  EXPECT_NEAR(exact.first(0.41), (exact.value(0.41 + h) - exact.value(0.41 - h)) / (2 * h), 1e-6);
  EXPECT_NEAR(exact.second(0.41), (exact.first(0.41 + h) - exact.first(0.41 - h)) / (2 * h), 1e-5);
}

TEST(Spectral, DominantFrequencyOfANonPowerOfTwoSinusoid) {
  const int n = 317;
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = 3.0 + std::sin(2 * std::numbers::pi * 0.0437 * i + 0.4);
  EXPECT_NEAR(dominant_frequency(x), 0.0437, 5e-4);
  EXPECT_EQ(dominant_frequency(Eigen::VectorXd::Constant(50, 2.0)), 0.0);
}

TEST(Spectral, LowpassKeepsTheSignalAndRemovesNoise) {
  const int n = 300;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  Eigen::VectorXd clean(n), noisy(n);
  for (int i = 0; i < n; ++i) {
    clean(i) = std::cos(2 * std::numbers::pi * 0.02 * i);
    noisy(i) = clean(i) + noise(rng);
  }
  double kept = 0.0;
  const Eigen::VectorXd filtered = lowpass(noisy, 0.06, &kept);
  EXPECT_NEAR(kept, 2 * 0.06 * 1.1, 0.03);
  EXPECT_LT((filtered - clean).norm() / std::sqrt(n), 0.25);
  EXPECT_LT((lowpass(clean, 0.06) - clean).cwiseAbs().maxCoeff(), 0.02);
}

TEST(Clean, CutOffGapFillingNeverExtrapolatesAndYIsFlipped) {
  io::TrackSet t;
  t.point_names = {"a", "b", "c", "d"};
  t.x = Eigen::MatrixXd::Zero(8, 4);
  t.y = Eigen::MatrixXd::Zero(8, 4);
  t.likelihood = Eigen::MatrixXd::Ones(8, 4);
  for (int f = 0; f < 8; ++f) {
    t.x.row(f).setConstant(f);
    t.y.row(f).setConstant(2.0 * f);
  }
  t.likelihood(0, 1) = 0.1;  // leading gap: not filled
  t.likelihood(3, 1) = 0.1;  // interior gap of 2: filled
  t.likelihood(4, 1) = 0.1;
  t.likelihood(6, 0) = 0.0;  // landmark missing, gap of 1: filled
  const CleanTracks c = clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, true);
  EXPECT_TRUE(std::isnan(c.x(0, 1)));
  EXPECT_NEAR(c.x(3, 1), 3.0, 1e-12);
  EXPECT_NEAR(c.y(4, 1), -8.0, 1e-12);
  EXPECT_TRUE(c.usable[6]);
  EXPECT_FALSE(c.usable[0]);  // only 3 of the 4 points remain
  EXPECT_EQ(c.points_dropped, 4);
  EXPECT_EQ(c.points_filled, 3);
  const CleanTracks strict = clean_tracks(t, {0, 1, 2, 3}, 0.6, 1, true);
  EXPECT_TRUE(std::isnan(strict.x(3, 1)));
}

TEST(Clean, OutliersInTimeAreDroppedThenFilled) {
  // One point moving steadily along x (0.5 units a frame: a running median follows it exactly),
  // with a one-frame and a two-frame jump; the others still.
  io::TrackSet t;
  t.point_names = {"a", "b", "c", "d"};
  const int frames = 30;
  for (int f = 0; f < frames; ++f) t.frames.push_back(f);
  t.x = Eigen::MatrixXd::Zero(frames, 4);
  t.y = Eigen::MatrixXd::Zero(frames, 4);
  t.likelihood = Eigen::MatrixXd::Ones(frames, 4);
  for (int f = 0; f < frames; ++f) t.x(f, 1) = 0.5 * f;
  t.y(10, 1) = 50.0;
  t.x(20, 1) = -40.0;
  t.x(21, 1) = -40.0;
  const CleanTracks off = clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, false);
  EXPECT_EQ(off.points_rejected, 0);
  EXPECT_EQ(off.y(10, 1), 50.0);
  const CleanTracks c = clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, false, {5, 2.0});
  EXPECT_EQ(c.points_rejected, 3);
  EXPECT_EQ(c.points_dropped, 0);
  EXPECT_EQ(c.points_filled, 3);
  for (int f = 0; f < frames; ++f) {
    EXPECT_NEAR(c.x(f, 1), 0.5 * f, 1e-12) << f;
    EXPECT_EQ(c.y(f, 1), 0.0) << f;
  }
  // Two-frame glitches at the trial's start and end, and just after a gap, are outvoted too: the
  // window shifts to the nearest valid frames there.
  io::TrackSet ends = t;
  ends.y(10, 1) = ends.x(20, 1) = ends.x(21, 1) = 0.0;
  for (int f = 0; f < frames; ++f) ends.x(f, 1) = 0.5 * f;
  ends.x(0, 1) = ends.x(1, 1) = 90.0;
  ends.x(frames - 2, 1) = ends.x(frames - 1, 1) = -90.0;
  ends.likelihood(12, 1) = ends.likelihood(13, 1) = 0.0;  // a gap, then two glitched frames
  ends.y(14, 1) = ends.y(15, 1) = 70.0;
  const CleanTracks shifted = clean_tracks(ends, {0, 1, 2, 3}, 0.6, 5, false, {5, 2.0});
  EXPECT_EQ(shifted.points_rejected, 6);
  for (int f = 2; f < frames - 2; ++f) {
    EXPECT_NEAR(shifted.x(f, 1), 0.5 * f, 1e-12) << f;
    EXPECT_EQ(shifted.y(f, 1), 0.0) << f;
  }
  EXPECT_TRUE(std::isnan(shifted.x(0, 1)));  // never extrapolated
  EXPECT_THROW(clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, false, {4, 2.0}), std::invalid_argument);
  EXPECT_THROW(clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, false, {27, 2.0}), std::invalid_argument);
  EXPECT_THROW(clean_tracks(t, {0, 1, 2, 3}, 0.6, 2, false, {5, 0.0}), std::invalid_argument);
  EXPECT_NEAR(median_polyline_length(t, {0, 2, 3}, 0.6), 0.0, 1e-12);
  t.x(5, 3) = 4.0;
  t.y(6, 3) = 3.0;
  t.y(7, 3) = 3.0;
  EXPECT_EQ(median_polyline_length(t, {2, 3}, 0.6), 0.0);
  t.likelihood.col(3).setZero();
  EXPECT_TRUE(std::isnan(median_polyline_length(t, {2, 3}, 0.6)));
}

TEST(SmoothingSpline, FirstDerivativeOnASortedGridIsThePointwiseOne) {
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(9, 0.05, 0.95);
  const Eigen::VectorXd y = (s.array() * 5.0).cos().matrix();
  const SmoothingSpline spline(s, y, 1e-3);
  // Before the first knot, on knots, between them and past the last.
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(41, 0.0, 1.0);
  const Eigen::VectorXd first = spline.first(grid);
  for (Eigen::Index k = 0; k < grid.size(); ++k) EXPECT_EQ(first(k), spline.first(grid(k)));
  EXPECT_EQ(spline.first(s)(4), spline.first(s(4)));
}

TEST(SmoothingSpline, RefusesKnotsAndValuesItCannotFit) {
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(5);
  Eigen::VectorXd repeated = s, nan_knot = s, nan_value = y;
  repeated(3) = repeated(2);
  nan_knot(1) = std::nan("");
  nan_value(4) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SmoothingSpline(repeated, y, 1e-3), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(s.reverse(), y, 1e-3), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(nan_knot, y, 1e-3), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(s, nan_value, 1e-3), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(s, y.head(4), 1e-3), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(s, y, -1.0), std::invalid_argument);
  EXPECT_THROW(SmoothingSpline(s.head(1), y.head(1), 1e-3), std::invalid_argument);
}

TEST(Midline, ALengthBeyondTheSquaresRangeIsStillMeasured) {
  Eigen::Matrix2Xd p(2, 3);
  p << 0.0, 3e200, 3e200, 0.0, 4e200, 5e200;
  const Midline m = make_midline(p);
  EXPECT_DOUBLE_EQ(m.chord_length, 6e200);
  EXPECT_DOUBLE_EQ(m.s(1), 5.0 / 6.0);
}

TEST(ChordFit, RecoversTheShapeOfAnExactSerpenoid) {
  const double xi = 0.8;
  const Eigen::Vector2d w(4.0, -2.5);
  Eigen::Matrix2Xd p(2, 41);
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  const int fine = 4000;
  int next = 0;
  for (int k = 0; k <= fine; ++k) {
    const double s = static_cast<double>(k) / fine;
    if (k == next * fine / 40) p.col(next++) = q;
    const double omega = 2 * std::numbers::pi * xi;
    const double phi = w.x() * (1 - std::cos(omega * (s + 0.5 / fine))) / omega +
                       w.y() * std::sin(omega * (s + 0.5 / fine)) / omega;
    q -= Eigen::Vector2d(std::cos(phi), std::sin(phi)) / fine;
  }
  const Midline m = make_midline(p);
  EXPECT_NEAR((fit_shape_to_chords(chord_angles(m), xi) - w).norm(), 0.0, 0.02);
  EXPECT_NEAR((fit_shape_to_points(p, m.s, xi, Eigen::Vector2d::Zero()) - w).norm(), 0.0, 0.01);
}

// Few markers on a strongly bent body: the body angle turns by more than 1/4 rad between some
// substeps, where the position fit takes sincos of the angle instead of its angle addition.
TEST(PointFit, RecoversAStronglyBentBodyFromFewMarkers) {
  const double xi = 1.2;
  const Eigen::Vector2d w(9.0, -7.0);
  const int markers = 9;
  Eigen::Matrix2Xd p(2, markers);
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  const int fine = 8000;
  int next = 0;
  for (int k = 0; k <= fine; ++k) {
    const double s = static_cast<double>(k) / fine;
    if (k == next * fine / (markers - 1)) p.col(next++) = q;
    const double omega = 2 * std::numbers::pi * xi;
    const double phi = w.x() * (1 - std::cos(omega * (s + 0.5 / fine))) / omega +
                       w.y() * std::sin(omega * (s + 0.5 / fine)) / omega;
    q -= Eigen::Vector2d(std::cos(phi), std::sin(phi)) / fine;
  }
  const Midline m = make_midline(p);
  // The model's midpoint rule, 3 substeps per marker interval, is 0.07 off the exact body here.
  EXPECT_NEAR((fit_shape_to_points(p, m.s, xi, w * 0.9) - w).norm(), 0.0, 0.1);
}

}  // namespace
}  // namespace undulate::kinematics
