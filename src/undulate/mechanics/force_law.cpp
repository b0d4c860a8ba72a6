#include "undulate/mechanics/force_law.hpp"

#include <utility>

namespace undulate::mechanics {

std::string law_name(const ForceLaw& law) {
  return std::visit([](const auto& l) { return std::string(l.name()); }, law);
}

bool is_linear(const ForceLaw& law) {
  return std::visit([](const auto& l) { return l.is_linear(); }, law);
}

bool is_load_proportional(const ForceLaw& law) {
  return std::visit([](const auto& l) { return l.is_load_proportional(); }, law);
}

bool is_odd(const ForceLaw& law) {
  return std::visit([](const auto& l) { return l.is_odd(); }, law);
}

bool is_smooth(const ForceLaw& law) {
  return std::visit([](const auto& l) { return l.is_smooth(); }, law);
}

ForceLaw isotropic(const ForceLaw& law) {
  return std::visit([](const auto& l) { return ForceLaw(l.isotropic()); }, law);
}

ElementForce element_force(const ForceLaw& law, const Eigen::Vector2d& v, const Eigen::Vector2d& t,
                           double weight, double epsilon) {
  return std::visit([&](const auto& l) { return l.evaluate(v, t, weight, epsilon); }, law);
}

SegmentForce CoulombLaw::segment_force(const SegmentVelocity& v, double epsilon,
                                       SegmentForceJacobian* jacobian) const {
  SegmentForce out = SegmentForce::Zero();
  if (jacobian != nullptr) jacobian->setZero();
  double split = v.ua;
  if (v.a1 != 0.0) {
    const double zero = -v.a0 / v.a1;
    if (zero > v.ua && zero < v.ub) split = zero;
  }
  for (const auto& [from, to] : {std::pair{v.ua, split}, std::pair{split, v.ub}}) {
    if (!(to > from)) continue;
    SegmentVelocity piece = v;
    piece.ua = from;
    piece.ub = to;
    const RootMoments m = root_moments(piece, 1.0, epsilon, jacobian != nullptr);
    const double mu = v.tangential(0.5 * (from + to)) > 0.0 ? mu_f : mu_b;
    add_moments(out, jacobian, 0, mu, v, 0, m);
    add_moments(out, jacobian, 3, mu_t, v, 2, m);
  }
  return out;
}

SegmentForce GranularLaw::segment_force(const SegmentVelocity& v, double epsilon,
                                        SegmentForceJacobian* jacobian) const {
  SegmentForce out = SegmentForce::Zero();
  if (jacobian != nullptr) jacobian->setZero();
  const RootMoments m = root_moments(v, 1.0, epsilon, jacobian != nullptr);
  RootMoments normal = root_moments(v, 1.0 + gamma0 * gamma0, epsilon, jacobian != nullptr);
  // f_n = −(c_f/√Q + c_S γ₀/√Q_c) z: one set of moments c_f m + c_S γ₀ m_c.
  normal.value = c_f * m.value + c_s * gamma0 * normal.value;
  if (jacobian != nullptr)
    normal.derivative = c_f * m.derivative + c_s * gamma0 * normal.derivative;
  add_moments(out, jacobian, 0, c_f, v, 0, m);
  add_moments(out, jacobian, 3, 1.0, v, 2, normal);
  return out;
}

}  // namespace undulate::mechanics
