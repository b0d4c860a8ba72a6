#pragma once

#include <array>
#include <complex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/field.hpp"

/// Vector calculus on a uniform 2-D shape grid (docs/mechanics.md "Connection vector fields"):
/// divergence and curl, the natural Helmholtz–Hodge decomposition and the Neumann potential
/// behind the minimum-perturbation body frame. Pure numerics: Eigen only.
namespace undulate::mechanics {

/// A planar vector field V = (u, v) on a FieldGrid's nodes, node k = j·points1 + i (r₁ fastest).
/// A row of the connection, (A_·1, A_·2), is one.
struct GridVectorField {
  Eigen::VectorXd u;
  Eigen::VectorXd v;
};

/// ∇·V = ∂u/∂r₁ + ∂v/∂r₂ at every node: central differences inside, second-order one-sided at
/// the edges (O(h²) throughout). InputError for a grid under 3 points per axis or a field of the
/// wrong size.
Eigen::VectorXd grid_divergence(const FieldGrid& grid, const GridVectorField& field);

/// The scalar curl ∂v/∂r₁ − ∂u/∂r₂ (for a connection row, its exterior derivative dA), with the
/// stencils of grid_divergence.
Eigen::VectorXd grid_curl(const FieldGrid& grid, const GridVectorField& field);

/// ‖V‖ = (∬ |V|² dr₁dr₂)^½ over the grid's window, trapezoid rule.
double grid_l2_norm(const FieldGrid& grid, const GridVectorField& field);

/// V = d + r + h (Bhatia, Pascucci & Bremer's natural Helmholtz–Hodge decomposition): d = ∇φ,
/// φ = G ∗ (∇·V), and r = (∂ψ/∂r₂, −∂ψ/∂r₁), ψ = −G ∗ (∇×V), with the free-space Green's
/// function G(ρ) = ln ρ / 2π convolved over the window only; h = V − d − r is both curl- and
/// divergence-free and carries what the window's boundary sees of sources outside it. No
/// boundary condition is imposed on d or r: each is what the window's own divergence or curl
/// induces.
struct HodgeDecomposition {
  /// d: curl-free (gradient) part.
  GridVectorField curl_free;
  /// r: divergence-free (rotational) part, induced by the window's curl.
  GridVectorField divergence_free;
  /// h: harmonic remainder.
  GridVectorField harmonic;
};

/// The natural decomposition on the grid: ∇·V and ∇×V by grid_divergence / grid_curl, the
/// convolutions with ∇G summed over the nodes with trapezoid weights (the singular own cell
/// integrated in closed form), the sums over the nodes as one periodic convolution by FFT
/// (Eigen's; O(N log N) in the node count N). InputError as grid_divergence.
HodgeDecomposition natural_hodge_decomposition(const FieldGrid& grid, const GridVectorField& field);

/// natural_hodge_decomposition for several fields on one grid: the convolution kernels'
/// transforms are computed once, at construction (InputError for a grid under 3 points per axis).
class NaturalHodge {
 public:
  explicit NaturalHodge(const FieldGrid& grid);
  /// InputError for a field of the wrong size.
  HodgeDecomposition decompose(const GridVectorField& field) const;
  /// Each of `fields` decomposed, in turn within one parallel region (the same numbers as one
  /// at a time).
  std::vector<HodgeDecomposition> decompose(const std::vector<GridVectorField>& fields) const;

 private:
  std::vector<HodgeDecomposition> decompose_each(
      std::span<const GridVectorField* const> fields) const;

  FieldGrid grid_;
  int p1_ = 0, p2_ = 0;
  // The transformed kernels, column by column (frequency k₂ fastest).
  Eigen::VectorXcd kernel_1_, kernel_2_;
  // The own cell's ∇G integrals (each over −2π) by the edges a node lies on, 3 · side_j + side_i
  // (side 0: first node of the axis, 1: inside, 2: last).
  std::array<std::array<double, 2>, 9> own_cell_{};
};

/// The potential φ minimising ∬ |V − ∇φ|² over the window (bilinear finite elements, exact 2 × 2
/// Gauss quadrature): the weak form of ∇²φ = ∇·V with the natural (Neumann) condition
/// ∂φ/∂n = V·n, so V − ∇φ is divergence-free and tangent to the boundary. Nodal values, O(h²);
/// the additive constant is fixed by φ = 0 at the window's centre (Keys-interpolated).
/// InputError as grid_divergence.
Eigen::VectorXd neumann_potential(const FieldGrid& grid, const GridVectorField& field);

/// The rows of A (x, y, θ) on a grid as vector fields over shape space.
using ConnectionRows = std::array<GridVectorField, 3>;

/// The rows of a computed field's connection.
ConnectionRows connection_rows(const Field& field);

/// One row's natural decomposition in numbers: its L² norm and each part's norm over it. The
/// parts are not orthogonal in general, so the shares need not add up in squares.
struct DecompositionShares {
  double norm = 0.0;
  /// ‖d‖/‖V‖.
  double curl_free = 0.0;
  /// ‖r‖/‖V‖: the curl share.
  double divergence_free = 0.0;
  /// ‖h‖/‖V‖.
  double harmonic = 0.0;
};

/// The shares of each row of a field's connection (x, y, θ); a row that is zero everywhere has
/// zero shares. InputError for a grid under 3 points per axis.
std::array<DecompositionShares, 3> connection_shares(const Field& field);

/// ∇f = (∂f/∂r₁, ∂f/∂r₂) of nodal values f, with the stencils of grid_divergence.
GridVectorField grid_gradient(const FieldGrid& grid, const Eigen::VectorXd& values);

/// Keys' bicubic interpolant of nodal values f at r, with its gradient when `gradient` is given:
/// C¹, exact for quadratics up to the edges (Keys' boundary extrapolation, so its slope at an
/// edge node is the one-sided second-order difference). Outside the window, the value at the
/// nearest edge point and zero slope across the edge.
double grid_interpolate(const FieldGrid& grid, const Eigen::VectorXd& values,
                        const Eigen::Vector2d& r, Eigen::Vector2d* gradient = nullptr);

}  // namespace undulate::mechanics
