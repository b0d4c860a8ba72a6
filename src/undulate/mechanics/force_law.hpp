#pragma once

#include <cmath>
#include <string>
#include <variant>

#include <Eigen/Core>

namespace undulate::mechanics {

/// Force on one contact element and its derivative with respect to the element's velocity.
struct ElementForce {
  Eigen::Vector2d force;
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

  ElementForce evaluate(const Eigen::Vector2d& v, const Eigen::Vector2d& t, double weight,
                        double /*epsilon*/) const {
    const Eigen::Vector2d n(-t.y(), t.x());
    ElementForce out;
    out.jacobian = -weight * (t * t.transpose() + drag_ratio * n * n.transpose());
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
};

/// Granular resistive force (Maladen et al. 2009 form; science.md §3), ψ the angle between v and t:
/// F_⊥ = C_S sin β₀ + C_F sin ψ, F_∥ = C_F cos ψ, tan β₀ = γ₀ sin ψ, against the velocity's parts.
/// Written on û: f = −w [C_F û + C_S g(û·n) n] with g(x) = γ₀x/√(1 + γ₀²x²), smooth in û.
/// Defaults are representative (drag anisotropy ≈ 2.8), not a calibration of a named medium.
struct GranularLaw {
  double c_s = 0.51;
  double c_f = 0.28;
  double gamma0 = 4.06;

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
};

using ForceLaw = std::variant<ViscousLaw, CoulombLaw, GranularLaw>;

/// True for the rate-independent (nonlinear, degree-1 homogeneous) laws.
bool is_rate_independent(const ForceLaw& law);
std::string law_name(const ForceLaw& law);

/// Evaluates any law (dispatch for tests and one-off use; the solver dispatches once per solve).
ElementForce element_force(const ForceLaw& law, const Eigen::Vector2d& v, const Eigen::Vector2d& t,
                           double weight, double epsilon);

}  // namespace undulate::mechanics
