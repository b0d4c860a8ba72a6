#pragma once

#include <cmath>
#include <string>
#include <variant>

#include <Eigen/Core>

#include "undulate/mechanics/segment_integral.hpp"

namespace undulate::mechanics {

/// Force on one contact element and its derivative with respect to the element's velocity.
struct ElementForce {
  Eigen::Vector2d force;
  /// ∂f/∂v.
  Eigen::Matrix2d jacobian;
};

/// Regularised unit velocity û = v/√(|v|² + ε²) and ∂û/∂v (science.md §3).
inline void regularised_direction(const Eigen::Vector2d& v, double epsilon, Eigen::Vector2d& u,
                                  Eigen::Matrix2d& du_dv) {
  const double norm = std::sqrt(v.squaredNorm() + epsilon * epsilon);
  u = v / norm;
  du_dv = (Eigen::Matrix2d::Identity() - u * u.transpose()) / norm;
}

/// Linear viscous drag (science.md §3): f = −w (c_t (v·t) t + c_n (v·n) n), c_t = 1,
/// c_n = drag_ratio. For a rigid link this integrates to GSP's −diag(L, kL, kL³/12).
struct ViscousLaw {
  double drag_ratio = 2.0;

  static constexpr const char* name() { return "viscous"; }
  static constexpr bool is_linear() { return true; }
  /// A fluid's drag is per length of body, whatever weight the body rests on it with.
  static constexpr bool is_load_proportional() { return false; }
  static constexpr bool is_odd() { return true; }
  static constexpr bool is_smooth() { return true; }
  /// The same law with its tangential coefficient in every direction.
  ViscousLaw isotropic() const { return {1.0}; }
  /// ∂f/∂v for unit weight; the exact drag matrix (the law is linear).
  Eigen::Matrix2d linear_drag(const Eigen::Vector2d& t) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    return -(t * t.transpose() + drag_ratio * n * n.transpose());
  }

  ElementForce evaluate(const Eigen::Vector2d& v, const Eigen::Vector2d& t, double weight,
                        double /*epsilon*/) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    ElementForce out;
    out.jacobian = weight * linear_drag(t);
    out.force = out.jacobian * v;
    return out;
  }
};

/// Anisotropic Coulomb friction (Hu et al. 2009; science.md §3):
/// f = −w [μ_t (û·n) n + (μ_f if û·t > 0 else μ_b)(û·t) t]. Coefficients are ratios.
struct CoulombLaw {
  double mu_t = 2.0;
  double mu_f = 1.0;
  double mu_b = 1.5;

  static constexpr const char* name() { return "coulomb"; }
  static constexpr bool is_linear() { return false; }
  static constexpr bool is_load_proportional() { return true; }
  /// Odd, and smooth, only without a forward/backward asymmetry (μ_f = μ_b): otherwise μ jumps
  /// where the velocity crosses the normal.
  bool is_odd() const { return mu_f == mu_b; }
  bool is_smooth() const { return mu_f == mu_b; }
  /// The same law with the forward coefficient μ_f in every direction.
  CoulombLaw isotropic() const { return {mu_f, mu_f, mu_f}; }
  /// A linear drag with the law's forward and lateral coefficients, per unit weight: the
  /// solver's starting guess, never its answer.
  Eigen::Matrix2d linear_drag(const Eigen::Vector2d& t) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    return -(mu_f * t * t.transpose() + mu_t * n * n.transpose());
  }

  ElementForce evaluate(const Eigen::Vector2d& v, const Eigen::Vector2d& t, double weight,
                        double epsilon) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    Eigen::Vector2d u;
    Eigen::Matrix2d du;
    regularised_direction(v, epsilon, u, du);
    const double mu_tangent = u.dot(t) > 0.0 ? mu_f : mu_b;
    const Eigen::Matrix2d m = mu_t * n * n.transpose() + mu_tangent * t * t.transpose();
    return {-weight * (m * u), -weight * (m * du)};
  }

  /// The law integrated exactly along an interval (segment_integral.hpp): f_t = −μ α/√Q,
  /// f_n = −μ_t z/√Q, split where α changes sign (μ_f where α > 0, μ_b where α < 0).
  SegmentForce segment_force(const SegmentVelocity& v, double epsilon,
                             SegmentForceJacobian* jacobian) const;
  /// segment_force for n intervals: out[i] (and jacobians[i], if given) for v[i].
  void segment_forces(const SegmentVelocity* v, int n, double epsilon, SegmentForce* out,
                      SegmentForceJacobian* jacobians) const;
};

/// Granular resistive force (Maladen et al. 2009 form; science.md §3), ψ the angle between v and t:
/// F_⊥ = C_S sin β₀ + C_F sin ψ, F_∥ = C_F cos ψ, tan β₀ = γ₀ sin ψ, against the velocity's parts.
/// Written on û: f = −w [C_F û + C_S g(û·n) n] with g(x) = γ₀x/√(1 + γ₀²x²), smooth in û.
/// Defaults are representative (drag anisotropy ≈ 2.8), not a calibration of a named medium.
struct GranularLaw {
  double c_s = 0.51;
  double c_f = 0.28;
  double gamma0 = 4.06;

  static constexpr const char* name() { return "granular"; }
  static constexpr bool is_linear() { return false; }
  static constexpr bool is_load_proportional() { return true; }
  static constexpr bool is_odd() { return true; }
  static constexpr bool is_smooth() { return true; }
  /// The same law with its forward resistance C_F in every direction (C_S = 0).
  GranularLaw isotropic() const { return {0.0, c_f, gamma0}; }
  /// A linear drag with the law's forward (C_F) and broadside (C_S sin β₀(90°) + C_F)
  /// resistances, per unit weight: the solver's starting guess, never its answer.
  Eigen::Matrix2d linear_drag(const Eigen::Vector2d& t) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    const double broadside = c_s * gamma0 / std::sqrt(1.0 + gamma0 * gamma0) + c_f;
    return -(c_f * t * t.transpose() + broadside * n * n.transpose());
  }

  ElementForce evaluate(const Eigen::Vector2d& v, const Eigen::Vector2d& t, double weight,
                        double epsilon) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    Eigen::Vector2d u;
    Eigen::Matrix2d du;
    regularised_direction(v, epsilon, u, du);
    const double x = u.dot(n);
    const double root = std::sqrt(1.0 + gamma0 * gamma0 * x * x);
    const double g = gamma0 * x / root;
    const double dg = gamma0 / (root * root * root);
    ElementForce out;
    out.force = -weight * (c_f * u + c_s * g * n);
    out.jacobian = -weight * (c_f * du + c_s * dg * n * (n.transpose() * du));
    return out;
  }

  /// The law integrated exactly along an interval (segment_integral.hpp): f_t = −C_F α/√Q,
  /// f_n = −C_F z/√Q − C_S γ₀ z/√Q_κ with κ = 1 + γ₀² (g(û·n) = γ₀ z/√Q_κ).
  SegmentForce segment_force(const SegmentVelocity& v, double epsilon,
                             SegmentForceJacobian* jacobian) const;
  /// segment_force for n intervals at once (integrate_terms' form for many, several intervals
  /// to a SIMD register): out[i] (and jacobians[i], if given) for v[i].
  void segment_forces(const SegmentVelocity* v, int n, double epsilon, SegmentForce* out,
                      SegmentForceJacobian* jacobians) const;
};

using ForceLaw = std::variant<ViscousLaw, CoulombLaw, GranularLaw>;

/// "viscous", "coulomb" or "granular".
std::string law_name(const ForceLaw& law);
/// Linear in the velocity (viscous); the others are rate independent (degree-0 homogeneous in v).
bool is_linear(const ForceLaw& law);
/// Whether a contact's weight is its supported load (ground) rather than its length (fluid).
bool is_load_proportional(const ForceLaw& law);
/// Odd in the velocity, f(−v) = −f(v): reversing every velocity reverses every force.
bool is_odd(const ForceLaw& law);
/// Differentiable in the velocity (for ε > 0): Newton steps and implicit derivatives apply.
bool is_smooth(const ForceLaw& law);
/// The law with its anisotropy removed (a foot's default law, docs/mechanics.md "Limbs").
ForceLaw isotropic(const ForceLaw& law);

/// Evaluates any law (dispatch for tests and one-off use; the solver dispatches once per solve).
ElementForce element_force(const ForceLaw& law, const Eigen::Vector2d& v, const Eigen::Vector2d& t,
                           double weight, double epsilon);

}  // namespace undulate::mechanics
