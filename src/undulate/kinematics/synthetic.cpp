#include "undulate/kinematics/synthetic.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace undulate::kinematics {

Eigen::Vector2d synthetic_shape(const SyntheticTrial& spec, int frame) {
  const double phase = 2.0 * std::numbers::pi * spec.frequency_hz * frame / spec.fps;
  // Clockwise in (w₁, w₂) is a head-to-tail wave.
  const Eigen::Vector2d local(
      spec.amplitude * std::cos(phase),
      (spec.head_to_tail ? -1.0 : 1.0) * spec.sigma * spec.amplitude * std::sin(phase));
  const double a = spec.orientation_deg * std::numbers::pi / 180.0;
  return {std::cos(a) * local.x() - std::sin(a) * local.y(),
          std::sin(a) * local.x() + std::cos(a) * local.y()};
}

io::TrackSet make_synthetic_trial(const SyntheticTrial& spec) {
  constexpr int kFine = 2000;
  const double omega = 2.0 * std::numbers::pi * spec.xi;
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  io::TrackSet t;
  t.source = "synthetic";
  t.format = "synthetic";
  for (int p = 0; p < spec.points; ++p) t.point_names.push_back("p" + std::to_string(p + 1));
  t.x.resize(spec.frames, spec.points);
  t.y.resize(spec.frames, spec.points);
  t.likelihood.resize(spec.frames, spec.points);
  Eigen::Matrix2Xd body(2, kFine + 1);
  for (int f = 0; f < spec.frames; ++f) {
    t.frames.push_back(f);
    const Eigen::Vector2d w = synthetic_shape(spec, f);
    // θ(s) = ∫κ exactly; positions by the trapezoidal rule on a fine grid; then centre of mass and
    // mean heading put on the forward-moving world frame.
    double mean_heading = 0.0;
    Eigen::VectorXd theta(kFine + 1);
    for (int k = 0; k <= kFine; ++k) {
      const double s = static_cast<double>(k) / kFine;
      theta(k) = w.x() * (1 - std::cos(omega * s)) / omega + w.y() * std::sin(omega * s) / omega;
      mean_heading += (k == 0 || k == kFine ? 0.5 : 1.0) * theta(k) / kFine;
    }
    body.col(0).setZero();
    for (int k = 1; k <= kFine; ++k) {
      const double a = theta(k - 1) - mean_heading, b = theta(k) - mean_heading;
      body.col(k) =
          body.col(k - 1) -
          0.5 / kFine * Eigen::Vector2d(std::cos(a) + std::cos(b), std::sin(a) + std::sin(b));
    }
    const Eigen::Vector2d centre = body.rowwise().mean();
    const double forward = spec.speed_bl_per_cycle * spec.frequency_hz * f / spec.fps;
    for (int p = 0; p < spec.points; ++p) {
      const int k =
          static_cast<int>(std::lround(static_cast<double>(p) * kFine / (spec.points - 1)));
      Eigen::Vector2d q = body.col(k) - centre + Eigen::Vector2d(forward, 0.0);
      double likelihood = 0.95;
      if (spec.noise > 0) q += Eigen::Vector2d(noise(rng), noise(rng));
      if (spec.dropout > 0 && uniform(rng) < spec.dropout) {
        likelihood = 0.1;
        q += Eigen::Vector2d(0.3 * (uniform(rng) - 0.5), 0.3 * (uniform(rng) - 0.5));
      }
      t.x(f, p) = spec.pixels_per_bl * (q.x() + 2.0);
      t.y(f, p) = spec.pixels_per_bl * (spec.y_down ? 2.0 - q.y() : q.y() + 2.0);
      t.likelihood(f, p) = likelihood;
    }
  }
  return t;
}

}  // namespace undulate::kinematics
