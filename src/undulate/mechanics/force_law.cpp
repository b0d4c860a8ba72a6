#include "undulate/mechanics/force_law.hpp"

namespace undulate::mechanics {

bool is_rate_independent(const ForceLaw& law) {
  return !std::holds_alternative<ViscousLaw>(law);
}

std::string law_name(const ForceLaw& law) {
  switch (law.index()) {
    case 0:
      return "viscous";
    case 1:
      return "coulomb";
    default:
      return "granular";
  }
}

ElementForce element_force(const ForceLaw& law, const Eigen::Vector2d& v, const Eigen::Vector2d& t,
                           double weight, double epsilon) {
  return std::visit([&](const auto& l) { return l.evaluate(v, t, weight, epsilon); }, law);
}

}  // namespace undulate::mechanics
