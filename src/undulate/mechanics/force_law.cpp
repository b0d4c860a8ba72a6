#include "undulate/mechanics/force_law.hpp"

#include <array>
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
  SegmentForceJacobian piece_jacobian;
  for (const auto& [from, to] : {std::pair{v.ua, split}, std::pair{split, v.ub}}) {
    if (!(to > from)) continue;
    SegmentVelocity piece = v;
    piece.ua = from;
    piece.ub = to;
    const double mu = v.tangential(0.5 * (from + to)) > 0.0 ? mu_f : mu_b;
    const LawTerm terms[2] = {{mu, false, 1.0}, {mu_t, true, 1.0}};
    out +=
        integrate_terms(piece, epsilon, terms, 2, jacobian != nullptr ? &piece_jacobian : nullptr);
    if (jacobian != nullptr) *jacobian += piece_jacobian;
  }
  return out;
}

void CoulombLaw::segment_forces(const SegmentVelocity* v, int n, double epsilon, SegmentForce* out,
                                SegmentForceJacobian* jacobians) const {
  for (int i = 0; i < n; ++i) {
    out[i] = segment_force(v[i], epsilon, jacobians != nullptr ? &jacobians[i] : nullptr);
  }
}

namespace {
// f_t = −C_F α/√Q, f_n = −(C_F/√Q + C_S γ₀/√Q_κ) z.
std::array<LawTerm, 3> granular_terms(const GranularLaw& law) {
  return {{{law.c_f, false, 1.0},
           {law.c_f, true, 1.0},
           {law.c_s * law.gamma0, true, 1.0 + law.gamma0 * law.gamma0}}};
}
}  // namespace

SegmentForce GranularLaw::segment_force(const SegmentVelocity& v, double epsilon,
                                        SegmentForceJacobian* jacobian) const {
  const auto terms = granular_terms(*this);
  return integrate_terms(v, epsilon, terms.data(), 3, jacobian);
}

void GranularLaw::segment_forces(const SegmentVelocity* v, int n, double epsilon, SegmentForce* out,
                                 SegmentForceJacobian* jacobians) const {
  const auto terms = granular_terms(*this);
  integrate_terms(v, n, epsilon, terms.data(), 3, out, jacobians);
}

}  // namespace undulate::mechanics
