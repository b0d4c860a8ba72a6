#include "undulate/mechanics/segment_integral.hpp"

#include <cmath>

#include <Eigen/Core>

namespace undulate::mechanics {
namespace {

// ∫ u^k Q_c^{-1/2} du, k = 0…3 (`root`), and with derivatives ∫ u^k Q_c^{-3/2} du, k = 0…5
// (`cube`), over [u_a, u_b].
struct Moments {
  double root[4] = {0, 0, 0, 0};
  double cube[6] = {0, 0, 0, 0, 0, 0};
};

bool needs_closed_form(const SegmentVelocity& v, double c, double eps2) {
  const double middle = 0.5 * (v.ua + v.ub);
  const double alpha = v.tangential(middle);
  const double z = v.b0 + v.b1 * middle;
  const double reach = 4.0 * (v.ub - v.ua);
  return alpha * alpha + c * z * z + eps2 < reach * reach * (v.a1 * v.a1 + c * v.b1 * v.b1);
}

// Moments in w = u − μ to moments in u: ∫ u^k g = Σ_i C(k, i) μ^{k−i} ∫ w^i g.
template <int N>
void shift(const double (&w)[N], double mu, double (&u)[N]) {
  double binomial[N] = {};
  for (int k = 0; k < N; ++k) {
    for (int i = k; i > 0; --i) binomial[i] += binomial[i - 1];
    binomial[0] = 1.0;
    double sum = 0.0, power = 1.0;
    for (int i = k; i >= 0; --i, power *= mu) sum += binomial[i] * power * w[i];
    u[k] = sum;
  }
}

// Q_c = q₂((u − μ)² + d²). With w = u − μ, ρ = √(w² + d²), s = √q₂ and A = [asinh(w/d)]:
// ∫ dw/(sρ) = A/s, ∫ w/(sρ) = [ρ]/s, ∫ w²/(sρ) = [wρ − d² asinh(w/d)]/(2s),
// ∫ w³/(sρ) = [(w² − 2d²)ρ]/(3s); and ∫ w^j/(s³ρ³) = [J_j]/s³ with J₀ = w/(d²ρ), J₁ = −1/ρ,
// J₂ = asinh(w/d) − w/ρ, J₃ = ρ + d²/ρ, J₄ = wρ/2 − 3d² asinh(w/d)/2 + d²w/ρ,
// J₅ = ρ³/3 − 2d²ρ − d⁴/ρ, each difference written without cancellation where it can be.
// 4q₀q₂ − q₁² = 4[c(a₀b₁ − b₀a₁)² + ε²q₂] has no cancellation.
void closed_form(const SegmentVelocity& v, double c, double eps2, bool derivatives, Moments& out) {
  const double q2 = v.a1 * v.a1 + c * v.b1 * v.b1;
  const double mu = -(v.a0 * v.a1 + c * v.b0 * v.b1) / q2;
  const double cross = v.a0 * v.b1 - v.b0 * v.a1;
  const double d2 = (c * cross * cross + eps2 * q2) / (q2 * q2);
  const double s = std::sqrt(q2);
  const double length = v.ub - v.ua;
  const double wa = v.ua - mu, wb = v.ub - mu;
  const double ra = std::sqrt(wa * wa + d2), rb = std::sqrt(wb * wb + d2);
  const double rho_difference = length * (wa + wb) / (ra + rb);
  // asinh(w/d) = ln((w + ρ)/d), with w + ρ = d²/(ρ − w) for w < 0; its difference as one
  // log1p of a difference with no cancellation when w_a, w_b share a sign.
  auto plus = [&](double w, double r) { return w >= 0.0 ? w + r : d2 / (r - w); };
  const double pa = plus(wa, ra), pb = plus(wb, rb);
  double asinh_difference = 0.0;
  if (wa >= 0.0) {
    asinh_difference = std::log1p((length + rho_difference) / pa);
  } else if (wb < 0.0) {
    asinh_difference = std::log1p(d2 * (length - rho_difference) / ((rb - wb) * (ra - wa)) / pa);
  } else {
    asinh_difference = std::log(pb / pa);
  }
  const double w_rho_difference = wb * rb - wa * ra;
  const double root[4] = {asinh_difference / s, rho_difference / s,
                          (w_rho_difference - d2 * asinh_difference) / (2.0 * s),
                          ((wb * wb - 2.0 * d2) * rb - (wa * wa - 2.0 * d2) * ra) / (3.0 * s)};
  shift(root, mu, out.root);
  if (!derivatives) return;
  const double rr = ra * rb;
  // [w/ρ]: a difference of two numbers near ±1 when w_a, w_b share a sign.
  const double w_over_rho =
      wa * wb > 0.0 ? d2 * length * (wa + wb) / (rr * (wb * ra + wa * rb)) : wb / rb - wa / ra;
  const double j0 =
      wa * wb > 0.0 ? length * (wa + wb) / (rr * (wb * ra + wa * rb)) : w_over_rho / d2;
  const double j1 = rho_difference / rr;
  const double s3 = q2 * s;
  const double cube[6] = {
      j0 / s3,
      j1 / s3,
      (asinh_difference - w_over_rho) / s3,
      rho_difference * (wa * wa * wb * wb + d2 * (wa * wa + wb * wb)) / (rr * (rr + d2)) / s3,
      (0.5 * w_rho_difference - 1.5 * d2 * asinh_difference + d2 * w_over_rho) / s3,
      (rho_difference * (rb * rb + rr + ra * ra) / 3.0 - 2.0 * d2 * rho_difference + d2 * d2 * j1) /
          s3};
  shift(cube, mu, out.cube);
}

// Four-point Gauss–Legendre on [u_a, u_b]: its nodes u and weights (the interval's half length
// included).
struct GaussRule {
  Eigen::Array4d u;
  Eigen::Array4d weights;
};
GaussRule gauss_rule(const SegmentVelocity& v) {
  const Eigen::Array4d nodes(-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                             0.8611363115940526);
  const Eigen::Array4d weights(0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538);
  const double half = 0.5 * (v.ub - v.ua);
  return {0.5 * (v.ua + v.ub) + half * nodes, half * weights};
}

// The moments by the Gauss rule, the four nodes at once.
void gauss(const SegmentVelocity& v, double c, double eps2, bool derivatives, Moments& out) {
  const auto [u, weights] = gauss_rule(v);
  const Eigen::Array4d alpha = v.a0 + v.a1 * u;
  const Eigen::Array4d z = v.b0 + v.b1 * u;
  const Eigen::Array4d inverse = (alpha.square() + c * z.square() + eps2).rsqrt();
  Eigen::Array4d term = weights * inverse;
  for (int k = 0; k < 4; ++k, term *= u) out.root[k] = term.sum();
  if (!derivatives) return;
  term = weights * inverse.cube();
  for (int k = 0; k < 6; ++k, term *= u) out.cube[k] = term.sum();
}

struct RootMoments {
  Eigen::Vector4d value = Eigen::Vector4d::Zero();
  Eigen::Matrix4d derivative = Eigen::Matrix4d::Zero();
};

RootMoments root_moments(const SegmentVelocity& v, double c, double epsilon, bool derivatives) {
  const double eps2 = epsilon * epsilon;
  Moments m;
  if (needs_closed_form(v, c, eps2)) {
    closed_form(v, c, eps2, derivatives, m);
  } else {
    gauss(v, c, eps2, derivatives, m);
  }
  RootMoments out;
  for (int k = 0; k < 4; ++k) out.value(k) = m.root[k];
  if (!derivatives) return out;
  // ∂/∂a₀ ∫ u^k/√Q_c = −∫ u^k α/Q_c^{3/2} with α = a₀ + a₁u; ∂/∂b₀: −c ∫ u^k z/Q_c^{3/2}.
  const double* n = m.cube;
  for (int k = 0; k < 4; ++k) {
    out.derivative.row(k) << -(v.a0 * n[k] + v.a1 * n[k + 1]), -(v.a0 * n[k + 1] + v.a1 * n[k + 2]),
        -c * (v.b0 * n[k] + v.b1 * n[k + 1]), -c * (v.b0 * n[k + 1] + v.b1 * n[k + 2]);
  }
  return out;
}

void add_moments(SegmentForce& sum, SegmentForceJacobian* jacobian, int row, double coefficient,
                 const SegmentVelocity& v, int parameter, const RootMoments& moments) {
  const double p0 = coefficient * (parameter == 0 ? v.a0 : v.b0);
  const double p1 = coefficient * (parameter == 0 ? v.a1 : v.b1);
  const auto& value = moments.value;
  sum.segment<3>(row) -= p0 * value.head<3>() + p1 * value.tail<3>();
  if (jacobian == nullptr) return;
  const auto& derivative = moments.derivative;
  jacobian->middleRows<3>(row) -= p0 * derivative.topRows<3>() + p1 * derivative.bottomRows<3>();
  jacobian->block<3, 1>(row, parameter) -= coefficient * value.head<3>();
  jacobian->block<3, 1>(row, parameter + 1) -= coefficient * value.tail<3>();
}

// The Gauss rule applied to the law itself: at the four nodes each term's value and its
// derivatives in (α, z), summed into f_t and f_n and their moments.
void gauss_terms(const SegmentVelocity& v, double eps2, const LawTerm* terms, int count,
                 SegmentForce& sum, SegmentForceJacobian* jacobian) {
  const auto [u, weights] = gauss_rule(v);
  const Eigen::Array4d alpha = v.a0 + v.a1 * u;
  const Eigen::Array4d z = v.b0 + v.b1 * u;
  const Eigen::Array4d alpha2 = alpha.square(), z2 = z.square();
  // Per row block (t, n): f, ∂f/∂α, ∂f/∂z at the nodes.
  Eigen::Array4d f[2] = {Eigen::Array4d::Zero(), Eigen::Array4d::Zero()};
  Eigen::Array4d df_dalpha[2] = {Eigen::Array4d::Zero(), Eigen::Array4d::Zero()};
  Eigen::Array4d df_dz[2] = {Eigen::Array4d::Zero(), Eigen::Array4d::Zero()};
  for (int i = 0; i < count; ++i) {
    const LawTerm& term = terms[i];
    const Eigen::Array4d inverse = (alpha2 + term.c * z2 + eps2).rsqrt();
    const Eigen::Array4d& p = term.normal ? z : alpha;
    const Eigen::Array4d g = term.coefficient * inverse;
    const int block = term.normal ? 1 : 0;
    f[block] -= g * p;
    if (jacobian == nullptr) continue;
    // ∂(p/√Q_c)/∂α = δ_{pα}/√Q_c − p α/Q_c^{3/2}, ∂/∂z = δ_{pz}/√Q_c − c p z/Q_c^{3/2}.
    const Eigen::Array4d g3 = g * inverse.square() * p;
    df_dalpha[block] += g3 * alpha;
    df_dz[block] += term.c * g3 * z;
    (term.normal ? df_dz : df_dalpha)[block] -= g;
  }
  Eigen::Array4d power = weights;
  for (int k = 0; k < 4; ++k, power *= u) {
    for (int block = 0; block < 2; ++block) {
      const int row = 3 * block + k;
      if (k < 3) sum(row) += (power * f[block]).sum();
      if (jacobian == nullptr) continue;
      const double by_alpha = (power * df_dalpha[block]).sum();
      const double by_z = (power * df_dz[block]).sum();
      // Column pairs (a₀, a₁), (b₀, b₁): ∂α/∂a₀ = 1, ∂α/∂a₁ = u.
      if (k < 3) {
        (*jacobian)(row, 0) += by_alpha;
        (*jacobian)(row, 2) += by_z;
      }
      if (k > 0) {
        (*jacobian)(row - 1, 1) += by_alpha;
        (*jacobian)(row - 1, 3) += by_z;
      }
    }
  }
}

}  // namespace

SegmentForce integrate_terms(const SegmentVelocity& v, double epsilon, const LawTerm* terms,
                             int count, SegmentForceJacobian* jacobian) {
  SegmentForce out = SegmentForce::Zero();
  if (jacobian != nullptr) jacobian->setZero();
  const double eps2 = epsilon * epsilon;
  bool closed = false;
  for (int i = 0; i < count; ++i) closed = closed || needs_closed_form(v, terms[i].c, eps2);
  if (!closed) {
    gauss_terms(v, eps2, terms, count, out, jacobian);
    return out;
  }
  // Consecutive terms with the same c share their moments.
  RootMoments m;
  for (int i = 0; i < count; ++i) {
    if (i == 0 || terms[i].c != terms[i - 1].c) {
      m = root_moments(v, terms[i].c, epsilon, jacobian != nullptr);
    }
    add_moments(out, jacobian, terms[i].normal ? 3 : 0, terms[i].coefficient, v,
                terms[i].normal ? 2 : 0, m);
  }
  return out;
}

}  // namespace undulate::mechanics
