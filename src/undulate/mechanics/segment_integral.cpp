#include "undulate/mechanics/segment_integral.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "undulate/mechanics/detail/vector_copies.hpp"

namespace undulate::mechanics {
namespace {

// ∫ u^k Q_c^{-1/2} du, k = 0…3 (`root`), and with derivatives ∫ u^k Q_c^{-3/2} du, k = 0…5
// (`cube`), over [u_a, u_b].
struct Moments {
  double root[4] = {0, 0, 0, 0};
  double cube[6] = {0, 0, 0, 0, 0, 0};
};

// How the moments of 1/√Q_c are integrated over the interval: by the distance from its centre
// to Q_c's complex zeros μ ± id, Q_c(centre) = q₂ · distance², in interval lengths. Ordered from
// the finest (std::min of two is the one both may take).
enum class Rule { closed_form, gauss8, gauss4 };
[[gnu::always_inline]] inline Rule rule_for(const SegmentVelocity& v, double c, double eps2) {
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
[[gnu::always_inline]] inline void shift(const double (&w)[N], double mu, double (&u)[N]) {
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
[[gnu::always_inline]] inline void closed_form(const SegmentVelocity& v, double c, double eps2,
                                               bool derivatives, Moments& out) {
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

// N-point Gauss–Legendre on [−1, 1] (N = 4, 8).
template <int N>
struct Gauss;
template <>
struct Gauss<4> {
  static constexpr double nodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                      0.8611363115940526};
  static constexpr double weights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                        0.3478548451374538};
};
template <>
struct Gauss<8> {
  static constexpr double nodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                      -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                      0.7966664774136267,  0.9602898564975363};
  static constexpr double weights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                        0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                        0.2223810344533745, 0.1012285362903763};
};

// The rule on [u_a, u_b]: its nodes u and weights (the interval's half length included).
template <int N>
struct GaussRule {
  Eigen::Array<double, N, 1> u;
  Eigen::Array<double, N, 1> weights;
};
template <int N>
[[gnu::always_inline]] inline GaussRule<N> gauss_rule(const SegmentVelocity& v) {
  using Nodes = Eigen::Array<double, N, 1>;
  const double half = 0.5 * (v.ub - v.ua);
  return {0.5 * (v.ua + v.ub) + half * Eigen::Map<const Nodes>(Gauss<N>::nodes),
          half * Eigen::Map<const Nodes>(Gauss<N>::weights)};
}

struct RootMoments {
  Eigen::Vector4d value = Eigen::Vector4d::Zero();
  Eigen::Matrix4d derivative = Eigen::Matrix4d::Zero();
};

// The moments in closed form, and their derivatives in (a₀, a₁, b₀, b₁).
[[gnu::always_inline]] inline RootMoments root_moments(const SegmentVelocity& v, double c,
                                                       double eps2, bool derivatives) {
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

[[gnu::always_inline]] inline void add_moments(SegmentForce& sum, SegmentForceJacobian* jacobian,
                                               int row, double coefficient,
                                               const SegmentVelocity& v, int parameter,
                                               const RootMoments& moments) {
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

// detail::Lanes<W>, one interval's to each lane: eight in the AVX-512 copy (one register), four
// in the others (one AVX2 register, or two SSE2 ones in the baseline's).
using detail::Lanes;

template <class Values>
constexpr bool is_eigen_array = std::is_base_of_v<Eigen::ArrayBase<Values>, Values>;

template <class Values>
[[gnu::always_inline]] inline void set_zero(Values& x) {
  if constexpr (is_eigen_array<Values>) {
    x.setZero();
  } else {
    x = Values{};
  }
}
// 1/√q, lanes by one vector square root and one division (the file is built without errno from
// sqrt).
template <class Values>
[[gnu::always_inline]] inline void reciprocal_sqrt(const Values& q, Values& out) {
  if constexpr (is_eigen_array<Values>) {
    out = q.rsqrt();
  } else {
    for (std::size_t l = 0; l < sizeof(Values) / sizeof(double); ++l) out[l] = std::sqrt(q[l]);
    out = 1.0 / out;
  }
}

// The law's terms at points (α, z), arrays of them (a Gauss rule's nodes, or one node of several
// intervals): the columns f_t, ∂f_t/∂α, ∂f_t/∂z, f_n, ∂f_n/∂α, ∂f_n/∂z (the derivatives left zero
// without `derivatives`).
template <class Values>
[[gnu::always_inline]] inline void nodal_terms(const Values& alpha, const Values& z, double eps2,
                                               const LawTerm* terms, int count, bool derivatives,
                                               Values (&nodal)[6]) {
  for (Values& column : nodal) set_zero(column);
  const Values alpha2 = alpha * alpha, z2 = z * z;
  Values inverse, inverse2;
  set_zero(inverse);
  set_zero(inverse2);
  for (int i = 0; i < count; ++i) {
    const LawTerm& term = terms[i];
    if (i == 0 || term.c != terms[i - 1].c) {  // consecutive terms with one c share 1/√Q_c
      const Values q = alpha2 + term.c * z2 + eps2;
      reciprocal_sqrt(q, inverse);
      inverse2 = inverse * inverse;
    }
    const Values& p = term.normal ? z : alpha;
    const Values g = term.coefficient * inverse;
    const int column = term.normal ? 3 : 0;
    nodal[column] -= g * p;
    if (!derivatives) continue;
    // ∂(p/√Q_c)/∂α = δ_{pα}/√Q_c − p α/Q_c^{3/2}, ∂/∂z = δ_{pz}/√Q_c − c p z/Q_c^{3/2}.
    const Values g3 = g * inverse2 * p;
    nodal[column + 1] += g3 * alpha;
    nodal[column + 2] += term.c * g3 * z;
    nodal[column + (term.normal ? 2 : 1)] -= g;
  }
}

// The moments of the nodal columns into the force and its Jacobian, moment(j, k) = ∫ u^k (column
// j), column pairs (a₀, a₁), (b₀, b₁) with ∂α/∂a₀ = 1, ∂α/∂a₁ = u: `store(entry, value)` adds or
// assigns (every entry of both is stored).
template <class Moment, class Store>
[[gnu::always_inline]] inline void store_nodal_moments(const Moment& moment, SegmentForce& sum,
                                                       SegmentForceJacobian* jacobian,
                                                       Store store) {
  for (int block = 0; block < 2; ++block) {
    const int row = 3 * block;
    for (int k = 0; k < 3; ++k) {
      store(sum(row + k), moment(row, k));
      if (jacobian == nullptr) continue;
      store((*jacobian)(row + k, 0), moment(row + 1, k));
      store((*jacobian)(row + k, 1), moment(row + 1, k + 1));
      store((*jacobian)(row + k, 2), moment(row + 2, k));
      store((*jacobian)(row + k, 3), moment(row + 2, k + 1));
    }
  }
}

// The Gauss rule applied to the law itself: at its N nodes each term's value and its
// derivatives in (α, z), summed into f_t and f_n, then all their moments in one product.
template <int N>
[[gnu::always_inline]] inline void gauss_terms(const SegmentVelocity& v, double eps2,
                                               const LawTerm* terms, int count, SegmentForce& sum,
                                               SegmentForceJacobian* jacobian) {
  using Nodes = Eigen::Array<double, N, 1>;
  const auto [u, weights] = gauss_rule<N>(v);
  Nodes columns[6];
  nodal_terms<Nodes>(v.a0 + v.a1 * u, v.b0 + v.b1 * u, eps2, terms, count, jacobian != nullptr,
                     columns);
  Eigen::Matrix<double, N, 6> nodal;
  for (int j = 0; j < 6; ++j) nodal.col(j) = columns[j].matrix();
  // moments(k, ·) = Σ_nodes w u^k (·), k = 0…3.
  Eigen::Matrix<double, N, 4> powers;
  powers.col(0) = weights.matrix();
  for (int k = 1; k < 4; ++k) powers.col(k) = (powers.col(k - 1).array() * u).matrix();
  const Eigen::Matrix<double, 4, 6> product = powers.transpose() * nodal;
  double moments[6][4];
  for (int j = 0; j < 6; ++j) {
    for (int k = 0; k < 4; ++k) moments[j][k] = product(k, j);
  }
  store_nodal_moments([&](int j, int k) { return moments[j][k]; }, sum, jacobian,
                      [](double& entry, double value) { entry += value; });
}

// The N-point rule across intervals, one to each of the W lanes: intervals index[0…lanes),
// lanes ≤ W (the remaining lanes repeat the last interval and are discarded).
template <int N, int W>
[[gnu::always_inline]] inline void gauss_lanes_body(const SegmentVelocity* v, const int* index,
                                                    int lanes, double eps2, const LawTerm* terms,
                                                    int count, SegmentForce* out,
                                                    SegmentForceJacobian* jacobians) {
  using Vector = Lanes<W>;
  Vector a0{}, a1{}, b0{}, b1{}, centre{}, half{};
  for (int l = 0; l < W; ++l) {
    const SegmentVelocity& s = v[index[std::min(l, lanes - 1)]];
    a0[l] = s.a0;
    a1[l] = s.a1;
    b0[l] = s.b0;
    b1[l] = s.b1;
    centre[l] = 0.5 * (s.ua + s.ub);
    half[l] = 0.5 * (s.ub - s.ua);
  }
  const bool derivatives = jacobians != nullptr;
  Vector moments[6][4] = {};
  for (int i = 0; i < N; ++i) {
    const Vector u = centre + half * Gauss<N>::nodes[i];
    const Vector alpha = a0 + a1 * u, z = b0 + b1 * u;
    Vector nodal[6];
    nodal_terms(alpha, z, eps2, terms, count, derivatives, nodal);
    Vector power = half * Gauss<N>::weights[i];
    for (int k = 0; k < 4; ++k) {
      if (k < 3) {
        moments[0][k] += power * nodal[0];
        moments[3][k] += power * nodal[3];
      }
      if (derivatives) {
        for (const int j : {1, 2, 4, 5}) moments[j][k] += power * nodal[j];
      }
      power *= u;
    }
  }
  // Each lane's entries assigned, none zeroed first (a block store read back at once stalls).
  for (int l = 0; l < lanes; ++l) {
    store_nodal_moments([&](int j, int k) { return moments[j][k][l]; }, out[index[l]],
                        derivatives ? &jacobians[index[l]] : nullptr,
                        [](double& entry, double value) { entry = value; });
  }
}

// Intervals waiting for a rule's W lanes.
template <int N, int W>
struct LaneQueue {
  int index[W];
  int size = 0;

  [[gnu::always_inline]] void push(int i, const SegmentVelocity* v, double eps2,
                                   const LawTerm* terms, int count, SegmentForce* out,
                                   SegmentForceJacobian* jacobians) {
    index[size++] = i;
    if (size == W) flush(v, eps2, terms, count, out, jacobians);
  }
  [[gnu::always_inline]] void flush(const SegmentVelocity* v, double eps2, const LawTerm* terms,
                                    int count, SegmentForce* out, SegmentForceJacobian* jacobians) {
    if (size == 0) return;
    gauss_lanes_body<N, W>(v, index, size, eps2, terms, count, out, jacobians);
    size = 0;
  }
};

void check_term_count(int count) {
  if (count < 0 || count > kMaxLawTerms) {
    throw std::invalid_argument("integrate_terms takes 0 to " + std::to_string(kMaxLawTerms) +
                                " law terms, got " + std::to_string(count));
  }
}

// One interval (terms checked).
[[gnu::always_inline]] inline SegmentForce integrate_one(const SegmentVelocity& v, double epsilon,
                                                         const LawTerm* terms, int count,
                                                         SegmentForceJacobian* jacobian) {
  SegmentForce out = SegmentForce::Zero();
  if (jacobian != nullptr) jacobian->setZero();
  const double eps2 = epsilon * epsilon;
  // Consecutive terms with the same c share their rule (and, in closed form, their moments); the
  // others are applied together, with the finer Gauss rule that any of their c needs.
  LawTerm gauss[kMaxLawTerms];
  int gauss_count = 0;
  Rule shared_rule = Rule::gauss4;
  for (int i = 0; i < count;) {
    int end = i + 1;
    while (end < count && terms[end].c == terms[i].c) ++end;
    const Rule rule = rule_for(v, terms[i].c, eps2);
    if (rule == Rule::closed_form) {
      const RootMoments m = root_moments(v, terms[i].c, eps2, jacobian != nullptr);
      for (int k = i; k < end; ++k) {
        add_moments(out, jacobian, terms[k].normal ? 3 : 0, terms[k].coefficient, v,
                    terms[k].normal ? 2 : 0, m);
      }
    } else {
      shared_rule = std::min(shared_rule, rule);
      for (int k = i; k < end; ++k) gauss[gauss_count++] = terms[k];
    }
    i = end;
  }
  if (gauss_count > 0) {
    if (shared_rule == Rule::gauss8) {
      gauss_terms<8>(v, eps2, gauss, gauss_count, out, jacobian);
    } else {
      gauss_terms<4>(v, eps2, gauss, gauss_count, out, jacobian);
    }
  }
  return out;
}

// Intervals v[0…n) (checked) on W lanes, the lanes and each interval's closed forms compiled into
// each instruction set's copy.
template <int W>
[[gnu::always_inline]] inline void integrate_batch(const SegmentVelocity* v, int n, double epsilon,
                                                   const LawTerm* terms, int count,
                                                   SegmentForce* out,
                                                   SegmentForceJacobian* jacobians) {
  const double eps2 = epsilon * epsilon;
  LaneQueue<4, W> four;
  LaneQueue<8, W> eight;
  for (int i = 0; i < n; ++i) {
    Rule rule = Rule::gauss4;
    for (int k = 0; k < count; ++k) {
      if (k == 0 || terms[k].c != terms[k - 1].c) {
        rule = std::min(rule, rule_for(v[i], terms[k].c, eps2));
      }
    }
    switch (rule) {
      case Rule::closed_form:
        out[i] = integrate_one(v[i], epsilon, terms, count,
                               jacobians != nullptr ? &jacobians[i] : nullptr);
        break;
      case Rule::gauss8:
        eight.push(i, v, eps2, terms, count, out, jacobians);
        break;
      case Rule::gauss4:
        four.push(i, v, eps2, terms, count, out, jacobians);
        break;
    }
  }
  four.flush(v, eps2, terms, count, out, jacobians);
  eight.flush(v, eps2, terms, count, out, jacobians);
}

}  // namespace

SegmentForce integrate_terms(const SegmentVelocity& v, double epsilon, const LawTerm* terms,
                             int count, SegmentForceJacobian* jacobian) {
  check_term_count(count);
  return integrate_one(v, epsilon, terms, count, jacobian);
}

void integrate_terms(const SegmentVelocity* v, int n, double epsilon, const LawTerm* terms,
                     int count, SegmentForce* out, SegmentForceJacobian* jacobians, VectorIsa isa) {
  check_term_count(count);
  if (n < 0 || (n > 0 && (v == nullptr || out == nullptr))) {
    throw std::invalid_argument(
        "integrate_terms needs n >= 0 intervals and, for n > 0, the "
        "intervals and an output for each");
  }
  if (!supports(isa)) {
    throw std::invalid_argument(std::string("integrate_terms: this processor cannot run the ") +
                                name(isa) + " copy");
  }
  detail::run_on<&integrate_batch<4>, &integrate_batch<4>, &integrate_batch<8>>(
      isa, v, n, epsilon, terms, count, out, jacobians);
}

}  // namespace undulate::mechanics
