#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "undulate/io/tracks.hpp"

namespace undulate::kinematics {

/// A synthetic tracked trial with a known body wave (tests, benchmarks, the demo):
/// κ(s, t) = w₁(t) sin 2πξs + w₂(t) cos 2πξs with (w₁, w₂) on an ellipse of flatness σ.
struct SyntheticTrial {
  double xi = 0.8;
  /// Semi-major axis of the (w₁, w₂) ellipse, BL⁻¹.
  double amplitude = 6.0;
  double sigma = 0.5;
  double orientation_deg = 30.0;
  bool head_to_tail = true;
  double frequency_hz = 2.0;
  double fps = 150.0;
  int frames = 300;
  int points = 21;
  /// Forward speed of the centre of mass, BL per cycle.
  double speed_bl_per_cycle = 0.3;
  /// Gaussian position noise, BL (each coordinate).
  double noise = 0.0;
  /// Probability that a point is a dropout (low likelihood, displaced position).
  double dropout = 0.0;
  /// Pixels per BL, and whether y points down as in video.
  double pixels_per_bl = 400.0;
  bool y_down = true;
  std::uint32_t seed = 1;
};

/// Tracked points "p1" … "pN" at uniform arc length, head first.
io::TrackSet make_synthetic_trial(const SyntheticTrial& spec);

/// The true (w₁, w₂) at frame t.
Eigen::Vector2d synthetic_shape(const SyntheticTrial& spec, int frame);

}  // namespace undulate::kinematics
