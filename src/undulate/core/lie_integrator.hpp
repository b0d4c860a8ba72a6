#pragma once

#include <functional>

#include "undulate/core/se2.hpp"

namespace undulate {

/// Time steppers for the reconstruction equation ġ = g·ξ̂(t) on SE(2) (science.md §5).
enum class LieScheme {
  /// g ← g·exp(h ξ(t + h/2)); second order.
  exponential_midpoint,
  /// Fourth-order Magnus expansion at the two Gauss–Legendre nodes:
  /// g ← g·exp(h/2 (ξ₁ + ξ₂) + √3 h²/12 [ξ₁, ξ₂]); fourth order.
  magnus4,
};

/// Global order of accuracy of a scheme.
int order(LieScheme scheme);
const char* name(LieScheme scheme);

struct LieIntegrationOptions {
  LieScheme scheme = LieScheme::magnus4;
  int steps = 1000;
};

/// Integrates ġ = g·ξ̂(t) for t from t0 to t1 with uniform steps, starting at `start_T_body`.
/// Returns the pose at t1 in the start frame. ξ(t) is called `steps · (1 or 2)` times.
Pose integrate_body_velocity(const std::function<Twist(double)>& body_velocity, double t0,
                             double t1, const LieIntegrationOptions& options,
                             const Pose& start_T_body = Pose::identity());

}  // namespace undulate
