#include "undulate/mechanics/segment_integral.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace undulate::mechanics {
namespace {

// ∫ u^k Q_c^{-1/2} du, k = 0…3 (`root`), and with derivatives ∫ u^k Q_c^{-3/2} du, k = 0…5
// (`cube`), over [u_a, u_b].
struct Moments {
  double root[4] = {0, 0, 0, 0};
  double cube[6] = {0, 0, 0, 0, 0, 0};
};

// How the moments of 1/√Q_c are integrated over the interval: by the distance from its centre
// to Q_c's complex zeros μ ± id, Q_c(centre) = q₂ · distance², in interval lengths.
enum class Rule { closed_form, gauss8, gauss4 };
Rule rule_for(const SegmentVelocity& v, double c, double eps2) {
  const double middle = 0.5 * (v.ua + v.ub);
  const double alpha = v.tangential(middle);
  const double z = v.b0 + v.b1 * middle;
  const double length = v.ub - v.ua;
  const double q2 = v.a1 * v.a1 + c * v.b1 * v.b1;
  const double q_middle = alpha * alpha + c * z * z + eps2;
  if (q_middle < 2.25 * length * length * q2) return Rule::closed_form;  // within 1.5 lengths
  if (q_middle < 16.0 * length * length * q2) return Rule::gauss8;       // within 4
  return Rule::gauss4;
}

// Moments in w = u − μ to moments in u: ∫ u^k g = Σ_i C(k, i) μ^{k−i} ∫ w^i g.
template <int N>
void shift(const double (&w)[N], double mu, double (&u)[N]) {
  static_assert(N <= 6);
  static constexpr double binomial[6][6] = {{1},          {1, 1},          {1, 2, 1},
                                            {1, 3, 3, 1}, {1, 4, 6, 4, 1}, {1, 5, 10, 10, 5, 1}};
  double power[N];
  power[0] = 1.0;
  for (int k = 1; k < N; ++k) power[k] = power[k - 1] * mu;
  for (int k = 0; k < N; ++k) {
    double sum = 0.0;
    for (int i = k; i >= 0; --i) sum += binomial[k][i] * power[k - i] * w[i];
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

// N-point Gauss–Legendre on [u_a, u_b] (N = 4, 8): its nodes u and weights (the interval's half
// length included).
template <int N>
struct GaussRule {
  Eigen::Array<double, N, 1> u;
  Eigen::Array<double, N, 1> weights;
};
template <int N>
GaussRule<N> gauss_rule(const SegmentVelocity& v) {
  static_assert(N == 4 || N == 8);
  Eigen::Array<double, N, 1> nodes, weights;
  if constexpr (N == 4) {
    nodes << -0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526;
    weights << 0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538;
  } else {
    nodes << -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
        0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363;
    weights << 0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
        0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763;
  }
  const double half = 0.5 * (v.ub - v.ua);
  return {0.5 * (v.ua + v.ub) + half * nodes, half * weights};
}

struct RootMoments {
  Eigen::Vector4d value = Eigen::Vector4d::Zero();
  Eigen::Matrix4d derivative = Eigen::Matrix4d::Zero();
};

// The moments in closed form, and their derivatives in (a₀, a₁, b₀, b₁).
RootMoments root_moments(const SegmentVelocity& v, double c, double eps2, bool derivatives) {
  Moments m;
  closed_form(v, c, eps2, derivatives, m);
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

// The Gauss rule applied to the law itself: at its N nodes each term's value and its
// derivatives in (α, z), summed into f_t and f_n, then all their moments in one product.
template <int N>
void gauss_terms(const SegmentVelocity& v, double eps2, const LawTerm* terms, int count,
                 SegmentForce& sum, SegmentForceJacobian* jacobian) {
  using Nodes = Eigen::Array<double, N, 1>;
  const auto [u, weights] = gauss_rule<N>(v);
  const Nodes alpha = v.a0 + v.a1 * u;
  const Nodes z = v.b0 + v.b1 * u;
  const Nodes alpha2 = alpha.square(), z2 = z.square();
  // Columns at the nodes: f_t, ∂f_t/∂α, ∂f_t/∂z, f_n, ∂f_n/∂α, ∂f_n/∂z.
  Eigen::Matrix<double, N, 6> nodal = Eigen::Matrix<double, N, 6>::Zero();
  Nodes inverse, inverse2;
  for (int i = 0; i < count; ++i) {
    const LawTerm& term = terms[i];
    if (i == 0 || term.c != terms[i - 1].c) {  // consecutive terms with one c share 1/√Q_c
      inverse = (alpha2 + term.c * z2 + eps2).rsqrt();
      inverse2 = inverse.square();
    }
    const Nodes& p = term.normal ? z : alpha;
    const Nodes g = term.coefficient * inverse;
    const int column = term.normal ? 3 : 0;
    nodal.col(column).array() -= g * p;
    if (jacobian == nullptr) continue;
    // ∂(p/√Q_c)/∂α = δ_{pα}/√Q_c − p α/Q_c^{3/2}, ∂/∂z = δ_{pz}/√Q_c − c p z/Q_c^{3/2}.
    const Nodes g3 = g * inverse2 * p;
    nodal.col(column + 1).array() += g3 * alpha;
    nodal.col(column + 2).array() += term.c * g3 * z;
    nodal.col(column + (term.normal ? 2 : 1)).array() -= g;
  }
  // moments(k, ·) = Σ_nodes w u^k (·), k = 0…3.
  Eigen::Matrix<double, N, 4> powers;
  powers.col(0) = weights.matrix();
  for (int k = 1; k < 4; ++k) powers.col(k) = (powers.col(k - 1).array() * u).matrix();
  const Eigen::Matrix<double, 4, 6> moments = powers.transpose() * nodal;
  for (int block = 0; block < 2; ++block) {
    const int row = 3 * block;
    sum.segment<3>(row) += moments.block<3, 1>(0, row);
    if (jacobian == nullptr) continue;
    // Column pairs (a₀, a₁), (b₀, b₁): ∂α/∂a₀ = 1, ∂α/∂a₁ = u.
    jacobian->block<3, 1>(row, 0) += moments.block<3, 1>(0, row + 1);
    jacobian->block<3, 1>(row, 1) += moments.block<3, 1>(1, row + 1);
    jacobian->block<3, 1>(row, 2) += moments.block<3, 1>(0, row + 2);
    jacobian->block<3, 1>(row, 3) += moments.block<3, 1>(1, row + 2);
  }
}

}  // namespace

SegmentForce integrate_terms(const SegmentVelocity& v, double epsilon, const LawTerm* terms,
                             int count, SegmentForceJacobian* jacobian) {
  if (count < 0 || count > kMaxLawTerms) {
    throw std::invalid_argument("integrate_terms takes 0 to " + std::to_string(kMaxLawTerms) +
                                " law terms, got " + std::to_string(count));
  }
  SegmentForce out = SegmentForce::Zero();
  if (jacobian != nullptr) jacobian->setZero();
  const double eps2 = epsilon * epsilon;
  // Consecutive terms with the same c share their rule (and, in closed form, their moments); the
  // terms for each Gauss rule are applied together.
  LawTerm gauss8[kMaxLawTerms], gauss4[kMaxLawTerms];
  int count8 = 0, count4 = 0;
  for (int i = 0; i < count;) {
    int end = i + 1;
    while (end < count && terms[end].c == terms[i].c) ++end;
    switch (rule_for(v, terms[i].c, eps2)) {
      case Rule::closed_form: {
        const RootMoments m = root_moments(v, terms[i].c, eps2, jacobian != nullptr);
        for (int k = i; k < end; ++k) {
          add_moments(out, jacobian, terms[k].normal ? 3 : 0, terms[k].coefficient, v,
                      terms[k].normal ? 2 : 0, m);
        }
        break;
      }
      case Rule::gauss8:
        for (int k = i; k < end; ++k) gauss8[count8++] = terms[k];
        break;
      case Rule::gauss4:
        for (int k = i; k < end; ++k) gauss4[count4++] = terms[k];
        break;
    }
    i = end;
  }
  if (count8 > 0) gauss_terms<8>(v, eps2, gauss8, count8, out, jacobian);
  if (count4 > 0) gauss_terms<4>(v, eps2, gauss4, count4, out, jacobian);
  return out;
}

}  // namespace undulate::mechanics
