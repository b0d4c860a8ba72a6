#include "undulate/mechanics/segment_integral.hpp"

#include <cmath>

#include <unsupported/Eigen/AutoDiff>

namespace undulate::mechanics {
namespace {

using Dual = Eigen::AutoDiffScalar<Eigen::Vector4d>;

double asinh_of(double x) {
  return std::asinh(x);
}
Dual asinh_of(const Dual& x) {
  return Dual(std::asinh(x.value()), x.derivatives() / std::sqrt(1.0 + x.value() * x.value()));
}

bool needs_closed_form(const SegmentVelocity& v, double c, double eps2) {
  const double middle = 0.5 * (v.ua + v.ub);
  const double alpha = v.tangential(middle);
  const double z = v.b0 + v.b1 * middle;
  const double reach = 4.0 * (v.ub - v.ua);
  return alpha * alpha + c * z * z + eps2 < reach * reach * (v.a1 * v.a1 + c * v.b1 * v.b1);
}

// Q_c = q₂((u − μ)² + d²): with w = u − μ, ρ = √(w² + d²) and s = √q₂,
// ∫ dw/(sρ) = asinh(w/d)/s, ∫ w dw/(sρ) = ρ/s, ∫ w² dw/(sρ) = (wρ − d² asinh(w/d))/(2s),
// ∫ w³ dw/(sρ) = (w² − 2d²)ρ/(3s). 4q₀q₂ − q₁² = 4[c(a₀b₁ − b₀a₁)² + ε²q₂] has no cancellation.
template <class S>
std::array<S, 4> closed_form(const S& a0, const S& a1, const S& b0, const S& b1, double c,
                             double eps2, double ua, double ub) {
  using std::sqrt;
  const S q2 = a1 * a1 + c * b1 * b1;
  const S mu = -(a0 * a1 + c * b0 * b1) / q2;
  const S cross = a0 * b1 - b0 * a1;
  const S d2 = (c * cross * cross + eps2 * q2) / (q2 * q2);
  const S d = sqrt(d2);
  const S s = sqrt(q2);
  const S wa = ua - mu;
  const S wb = ub - mu;
  const S ra = sqrt(wa * wa + d2);
  const S rb = sqrt(wb * wb + d2);
  const S w0 = (asinh_of(wb / d) - asinh_of(wa / d)) / s;
  const S w1 = (ub - ua) * (wa + wb) / ((ra + rb) * s);
  const S w2 = (wb * rb - wa * ra - d2 * s * w0) / (2.0 * s);
  const S w3 = ((wb * wb - 2.0 * d2) * rb - (wa * wa - 2.0 * d2) * ra) / (3.0 * s);
  return {w0, w1 + mu * w0, w2 + 2.0 * mu * w1 + mu * mu * w0,
          w3 + 3.0 * mu * w2 + 3.0 * mu * mu * w1 + mu * mu * mu * w0};
}

}  // namespace

RootMoments root_moments(const SegmentVelocity& v, double c, double epsilon, bool derivatives) {
  const double eps2 = epsilon * epsilon;
  RootMoments out;
  if (needs_closed_form(v, c, eps2)) {
    if (!derivatives) {
      const auto m = closed_form(v.a0, v.a1, v.b0, v.b1, c, eps2, v.ua, v.ub);
      for (int k = 0; k < 4; ++k) out.value(k) = m[k];
      return out;
    }
    const auto m = closed_form(Dual(v.a0, 4, 0), Dual(v.a1, 4, 1), Dual(v.b0, 4, 2),
                               Dual(v.b1, 4, 3), c, eps2, v.ua, v.ub);
    for (int k = 0; k < 4; ++k) {
      out.value(k) = m[k].value();
      out.derivative.row(k) = m[k].derivatives().transpose();
    }
    return out;
  }
  // Four-point Gauss–Legendre on [u_a, u_b].
  const double length = v.ub - v.ua;
  const double middle = 0.5 * (v.ua + v.ub);
  constexpr double kNodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                0.8611363115940526};
  constexpr double kWeights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                  0.3478548451374538};
  // ∫ u^k α/Q^{3/2} and ∫ u^k z/Q^{3/2}, k = 0…4.
  double alpha_moment[5] = {0, 0, 0, 0, 0};
  double normal_moment[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const double u = middle + 0.5 * length * kNodes[i];
    const double weight = 0.5 * length * kWeights[i];
    const double alpha = v.tangential(u);
    const double z = v.b0 + v.b1 * u;
    const double inverse = 1.0 / std::sqrt(alpha * alpha + c * z * z + eps2);
    double power = weight * inverse;
    for (int k = 0; k < 4; ++k, power *= u) out.value(k) += power;
    if (!derivatives) continue;
    power = weight * inverse * inverse * inverse;
    for (int k = 0; k < 5; ++k, power *= u) {
      alpha_moment[k] += power * alpha;
      normal_moment[k] += power * z;
    }
  }
  if (derivatives) {
    for (int k = 0; k < 4; ++k) {
      out.derivative.row(k) << -alpha_moment[k], -alpha_moment[k + 1], -c * normal_moment[k],
          -c * normal_moment[k + 1];
    }
  }
  return out;
}

void add_moments(SegmentForce& sum, SegmentForceJacobian* jacobian, int row, double coefficient,
                 const SegmentVelocity& v, int parameter, const RootMoments& moments) {
  const double p0 = parameter == 0 ? v.a0 : v.b0;
  const double p1 = parameter == 0 ? v.a1 : v.b1;
  for (int k = 0; k < 3; ++k) {
    sum(row + k) -= coefficient * (p0 * moments.value(k) + p1 * moments.value(k + 1));
    if (jacobian == nullptr) continue;
    jacobian->row(row + k) -=
        coefficient * (p0 * moments.derivative.row(k) + p1 * moments.derivative.row(k + 1));
    (*jacobian)(row + k, parameter) -= coefficient * moments.value(k);
    (*jacobian)(row + k, parameter + 1) -= coefficient * moments.value(k + 1);
  }
}

}  // namespace undulate::mechanics
