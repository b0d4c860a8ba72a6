#pragma once

#include <Eigen/Core>

#include "undulate/mechanics/vector_isa.hpp"

/// Exact integrals of a rate-independent law along a straight trunk segment (docs/mechanics.md
/// "Quadrature of the trunk"). The law sees the velocity's components in the segment's frame,
/// interpolated linearly in u from its head node to its tail node:
/// α(u) = a₀ + a₁u along the tangent, z(u) = b₀ + b₁u along the normal, so the regularised speed
/// is √Q with Q(u) = α² + z² + ε² a quadratic in u, and every law here is a sum of terms α/√Q and
/// z/√Q_c, Q_c = α² + c z² + ε².
namespace undulate::mechanics {

/// The velocity the law sees along u ∈ [u_a, u_b]: (a₀ + a₁u, b₀ + b₁u) in the element's frame.
/// The interval is fixed: a law that splits it where its force has a kink (Coulomb's μ_f/μ_b)
/// splits where the integrand vanishes, so the split point's motion adds nothing to a gradient.
struct SegmentVelocity {
  double a0 = 0.0;
  double a1 = 0.0;
  double b0 = 0.0;
  double b1 = 0.0;
  double ua = 0.0;
  double ub = 0.0;

  double tangential(double u) const { return a0 + a1 * u; }
};

/// The force per unit weight per length integrated over the interval, in the element's frame:
/// (∫ f_t, ∫ u f_t, ∫ u² f_t, ∫ f_n, ∫ u f_n, ∫ u² f_n) du, and optionally its derivatives with
/// respect to (a₀, a₁, b₀, b₁).
using SegmentForce = Eigen::Matrix<double, 6, 1>;
using SegmentForceJacobian = Eigen::Matrix<double, 6, 4>;

/// One term of a rate-independent law in the element's frame: f_t (or f_n, if `normal`) gains
/// −coefficient · α/√Q_c (or z/√Q_c), Q_c = α² + c z² + ε².
struct LawTerm {
  double coefficient = 0.0;
  bool normal = false;
  double c = 1.0;
};

/// The most terms integrate_terms takes.
inline constexpr int kMaxLawTerms = 4;

/// The terms' force integrated over the interval, and with a `jacobian` its derivatives (at most
/// kMaxLawTerms terms). With m_k = ∫ u^k/√Q_c du, k = 0…3: a term adds −coefficient (p₀m_k +
/// p₁m_{k+1}) to row k (or 3 + k), k = 0…2, (p₀, p₁) = (a₀, a₁) or (b₀, b₁). By the distance from
/// the interval's centre to Q_c's complex zeros (where the speed nearly vanishes), for each c:
/// within 1.5 interval lengths the m_k in closed form (their rounding grows with powers of that
/// distance), with their derivatives ∂m_k/∂a₀ = −∫u^k α/Q_c^{3/2}, ∂m_k/∂a₁ = −∫u^{k+1} α/Q_c^{3/2}
/// (c z for b₀, b₁), from the moments ∫u^k/Q_c^{3/2}, k = 0…5, also in closed form; the other
/// terms together by one Gauss rule of the law's terms: the eight-point one if any of their c has
/// its zeros within 4 lengths, else the four-point one. The zeros
/// then lie outside the rule's Bernstein ellipse of ρ = 5.8 or 16 (ρ^{−2N} ≈ 6e-13 or 2.5e-10):
/// at the switches ∫1/√Q_c is within about 1e-12 or 4e-10 of exact, its higher moments (and the
/// derivatives) less closely relative to their own size (the four-point u² moment 2e-8), which
/// per segment leaves the residual's steps below the force tolerance a Newton solve converges to
/// (docs/mechanics.md "Quadrature of the trunk").
SegmentForce integrate_terms(const SegmentVelocity& v, double epsilon, const LawTerm* terms,
                             int count, SegmentForceJacobian* jacobian);

/// integrate_terms for n intervals at once: out[i] (and jacobians[i], if given) for interval v[i].
/// The same rules at each node; the intervals whose terms all take a Gauss rule are integrated
/// eight at a time in the AVX-512 copy, four in the others, one interval to each SIMD lane.
/// Compiled for each instruction set (`isa`, by default the processor's widest): the baseline's
/// arithmetic is the single interval's, the others fuse multiplies and adds, and the sums over the
/// nodes may round differently (by a few units in the last place); std::invalid_argument for an isa
/// the processor lacks.
void integrate_terms(const SegmentVelocity* v, int n, double epsilon, const LawTerm* terms,
                     int count, SegmentForce* out, SegmentForceJacobian* jacobians,
                     VectorIsa isa = vector_isa());

}  // namespace undulate::mechanics
