#include "undulate/core/lie_integrator.hpp"

#include <cmath>
#include <string>

#include "undulate/core/error.hpp"

namespace undulate {

int order(LieScheme scheme) {
  return scheme == LieScheme::magnus4 ? 4 : 2;
}

const char* name(LieScheme scheme) {
  return scheme == LieScheme::magnus4 ? "magnus4" : "exponential_midpoint";
}

Pose integrate_body_velocity(const std::function<Twist(double)>& body_velocity, double t0,
                             double t1, const LieIntegrationOptions& options,
                             const Pose& start_T_body) {
  UNDULATE_ASSERT(options.steps > 0, "integration needs at least one step");
  const double h = (t1 - t0) / options.steps;
  Pose g = start_T_body;
  if (options.scheme == LieScheme::exponential_midpoint) {
    for (int i = 0; i < options.steps; ++i) {
      g = g * Pose::exp(h * body_velocity(t0 + (i + 0.5) * h));
    }
    return g;
  }
  const double offset = std::sqrt(3.0) / 6.0;
  const double commutator_weight = std::sqrt(3.0) / 12.0 * h * h;
  for (int i = 0; i < options.steps; ++i) {
    const double t = t0 + i * h;
    const Twist xi1 = body_velocity(t + (0.5 - offset) * h);
    const Twist xi2 = body_velocity(t + (0.5 + offset) * h);
    g = g * Pose::exp((h / 2.0) * (xi1 + xi2) + commutator_weight * bracket(xi1, xi2));
  }
  return g;
}

}  // namespace undulate
