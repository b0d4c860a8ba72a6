#include "undulate/mechanics/hodge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <unsupported/Eigen/FFT>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/grid_interpolation.hpp"

namespace undulate::mechanics {
namespace {

double spacing(const std::array<double, 2>& range, int points) {
  return (range[1] - range[0]) / (points - 1);
}

void check(const FieldGrid& grid, const GridVectorField* field, const Eigen::VectorXd* values) {
  if (grid.points1 < 3 || grid.points2 < 3) {
    throw InputError("a grid for vector calculus needs at least 3 points per axis, got " +
                     std::to_string(grid.points1) + " × " + std::to_string(grid.points2));
  }
  if (!(grid.r1[0] < grid.r1[1]) || !(grid.r2[0] < grid.r2[1])) {
    throw InputError("a grid's ranges need lower < upper");
  }
  const auto n = static_cast<Eigen::Index>(grid.size());
  if ((field != nullptr && (field->u.size() != n || field->v.size() != n)) ||
      (values != nullptr && values->size() != n)) {
    throw InputError("a grid field needs one value per node (" + std::to_string(n) + ")");
  }
}

// ∂f/∂r along one axis at node (i, j): `stride` steps one node along it, `count` nodes on it.
double derivative(const Eigen::VectorXd& f, int k, int index, int count, int stride, double h) {
  if (index == 0) return (-3.0 * f(k) + 4.0 * f(k + stride) - f(k + 2 * stride)) / (2.0 * h);
  if (index == count - 1) {
    return (3.0 * f(k) - 4.0 * f(k - stride) + f(k - 2 * stride)) / (2.0 * h);
  }
  return (f(k + stride) - f(k - stride)) / (2.0 * h);
}

double d_dr1(const FieldGrid& grid, const Eigen::VectorXd& f, int k) {
  return derivative(f, k, k % grid.points1, grid.points1, 1, spacing(grid.r1, grid.points1));
}

double d_dr2(const FieldGrid& grid, const Eigen::VectorXd& f, int k) {
  return derivative(f, k, k / grid.points1, grid.points2, grid.points1,
                    spacing(grid.r2, grid.points2));
}

// 0 for the first node of an axis of `count` nodes, 2 for the last, 1 between.
int edge_side(int index, int count) {
  return index == 0 ? 0 : index == count - 1 ? 2 : 1;
}

// Trapezoid weight of node (i) on an axis of `count` nodes, spacing h.
double trapezoid(int index, int count, double h) {
  return index == 0 || index == count - 1 ? 0.5 * h : h;
}

// ∫₀ᵃ∫₀ᵇ x / (x² + y²) dy dx, a, b ≥ 0.
double corner_integral(double a, double b) {
  if (a <= 0.0 || b <= 0.0) return 0.0;
  return a * std::atan(b / a) + 0.5 * b * std::log1p(a * a / (b * b));
}

// Time of one Eigen (kissfft) transform of length n = 2^a 3^b 5^c, in ns on the machine of
// docs/performance.md: n times a constant and a term per butterfly stage (kissfft takes radix 4
// first, then 2, 3, 5), fitted to the 134 such lengths 8…4500 (median error 4 %).
double transform_cost(int n) {
  int twos = 0, threes = 0, fives = 0;
  int rest = n;
  for (; rest % 2 == 0; rest /= 2) ++twos;
  for (; rest % 3 == 0; rest /= 3) ++threes;
  for (; rest % 5 == 0; rest /= 5) ++fives;
  UNDULATE_ASSERT(rest == 1, "transform_cost: a length with a factor other than 2, 3, 5");
  return n * (1.73 + 1.66 * (twos / 2) + 1.19 * (twos % 2) + 1.12 * threes + 1.18 * fives);
}

// The period for a grid axis of `points` nodes: a 2^a 3^b 5^c of at least 2·points − 1, the one
// of least modelled cost for `points` + n lines of its length, as a field's transforms take on a
// square grid (216 for 101 nodes costs 14 % more than the 225 chosen, measured). Chosen per axis,
// so on a grid far from square not always the cheapest pair; the sums change only in rounding.
int transform_size(int points) {
  const int minimum = 2 * points - 1;
  int best = 0;
  double best_cost = 0.0;
  for (int n = minimum; n <= 2 * minimum; ++n) {
    int rest = n;
    for (int p : {2, 3, 5}) {
      while (rest % p == 0) rest /= p;
    }
    if (rest != 1) continue;
    const double cost = (points + n) * transform_cost(n);
    if (best == 0 || cost < best_cost) {
      best = n;
      best_cost = cost;
    }
  }
  return best;
}

// 2-D discrete Fourier transform of a periodic p1 × p2 array (row-major: p2 rows of p1), by
// Eigen's FFT along each axis in turn, lines in parallel; the inverse unscaled. Only the first
// `rows` rows are nonzero (forward) or wanted (inverse): the others' row transforms are skipped.
// Columns are gathered four at a time: each row's four values lie in one or two cache lines.
void transform(std::complex<double>* values, int p1, int p2, int rows, bool inverse) {
  constexpr int kColumns = 4;
#pragma omp parallel
  {
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::Unscaled);
    std::array<std::vector<std::complex<double>>, kColumns> lines, outs;
    for (auto* buffers : {&lines, &outs}) {
      for (auto& buffer : *buffers) buffer.resize(static_cast<std::size_t>(std::max(p1, p2)));
    }
    const auto run = [&](std::complex<double>* out, const std::complex<double>* in, int count) {
      if (inverse) {
        fft.inv(out, in, count);
      } else {
        fft.fwd(out, in, count);
      }
    };
    const auto along_rows = [&] {
#pragma omp for schedule(static)
      for (int j = 0; j < rows; ++j) {
        std::complex<double>* row = values + static_cast<std::size_t>(j) * p1;
        run(outs[0].data(), row, p1);
        std::copy_n(outs[0].data(), p1, row);
      }
    };
    if (!inverse) along_rows();
#pragma omp for schedule(static)
    for (int first = 0; first < p1; first += kColumns) {
      const int count = std::min(kColumns, p1 - first);
      for (int k = 0; k < p2; ++k) {
        const std::complex<double>* at = values + static_cast<std::size_t>(k) * p1 + first;
        for (int c = 0; c < count; ++c) lines[c][k] = at[c];
      }
      for (int c = 0; c < count; ++c) run(outs[c].data(), lines[c].data(), p2);
      for (int k = 0; k < p2; ++k) {
        std::complex<double>* at = values + static_cast<std::size_t>(k) * p1 + first;
        for (int c = 0; c < count; ++c) at[c] = outs[c][k];
      }
    }
    if (inverse) along_rows();
  }
}

}  // namespace

Eigen::VectorXd grid_divergence(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  Eigen::VectorXd out(grid.size());
  for (int k = 0; k < grid.size(); ++k) out(k) = d_dr1(grid, field.u, k) + d_dr2(grid, field.v, k);
  return out;
}

Eigen::VectorXd grid_curl(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  Eigen::VectorXd out(grid.size());
  for (int k = 0; k < grid.size(); ++k) out(k) = d_dr1(grid, field.v, k) - d_dr2(grid, field.u, k);
  return out;
}

GridVectorField grid_gradient(const FieldGrid& grid, const Eigen::VectorXd& values) {
  check(grid, nullptr, &values);
  GridVectorField out{Eigen::VectorXd(grid.size()), Eigen::VectorXd(grid.size())};
  for (int k = 0; k < grid.size(); ++k) {
    out.u(k) = d_dr1(grid, values, k);
    out.v(k) = d_dr2(grid, values, k);
  }
  return out;
}

double grid_l2_norm(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  const double h1 = spacing(grid.r1, grid.points1);
  const double h2 = spacing(grid.r2, grid.points2);
  double sum = 0.0;
  for (int k = 0; k < grid.size(); ++k) {
    const double w = trapezoid(k % grid.points1, grid.points1, h1) *
                     trapezoid(k / grid.points1, grid.points2, h2);
    sum += w * (field.u(k) * field.u(k) + field.v(k) * field.v(k));
  }
  return std::sqrt(sum);
}

NaturalHodge::NaturalHodge(const FieldGrid& grid) : grid_(grid) {
  check(grid, nullptr, nullptr);
  const int n1 = grid.points1;
  const int n2 = grid.points2;
  const double h1 = spacing(grid.r1, n1);
  const double h2 = spacing(grid.r2, n2);
  // The sums over the window, Σ_k' ∇G(r_k − r_k') w_k' s_k', are a linear convolution; as a
  // periodic one, with a period ≥ 2n − 1 per axis that holds every node offset Δ = (di·h1, dj·h2)
  // once, they cost three FFTs per field: O(N log N) instead of N² terms. The kernels ∇G(Δ) =
  // Δ / (2π|Δ|²) are transformed here, once per grid.
  p1_ = transform_size(n1);
  p2_ = transform_size(n2);
  // Both kernels are real: one complex transform of K₁ + iK₂ carries them, split by the
  // symmetry of a real array's transform, F(K₁)(k) = (Z(k) + Z(−k)*)/2 and
  // F(K₂)(k) = (Z(k) − Z(−k)*)/2i.
  Eigen::VectorXcd kernels(static_cast<Eigen::Index>(p1_) * p2_);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < p2_; ++j) {
    // Row j holds the offsets dj = j and, past the middle, dj = j − p2 (likewise along i).
    const int dj = j < n2 ? j : j - p2_;
    for (int i = 0; i < p1_; ++i) {
      const int di = i < n1 ? i : i - p1_;
      std::complex<double>& value = kernels(static_cast<Eigen::Index>(j) * p1_ + i);
      if ((di == 0 && dj == 0) || di <= -n1 || dj <= -n2) {
        value = 0.0;
        continue;
      }
      const double x = di * h1;
      const double y = dj * h2;
      const double scale = 1.0 / (2.0 * std::numbers::pi * (x * x + y * y));
      value = {x * scale, y * scale};
    }
  }
  transform(kernels.data(), p1_, p2_, p2_, false);
  kernel_1_.resize(kernels.size());
  kernel_2_.resize(kernels.size());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < p2_; ++j) {
    const Eigen::Index row = static_cast<Eigen::Index>(j) * p1_;
    const Eigen::Index mirrored_row = static_cast<Eigen::Index>((p2_ - j) % p2_) * p1_;
    for (int i = 0; i < p1_; ++i) {
      const std::complex<double> z = kernels(row + i);
      const std::complex<double> mirrored = std::conj(kernels(mirrored_row + (p1_ - i) % p1_));
      kernel_1_(row + i) = 0.5 * (z + mirrored);
      kernel_2_(row + i) = std::complex<double>(0.0, -0.5) * (z - mirrored);
    }
  }
  // A node's own cell, [−left, right] × [−down, up] about it: ∫ ∇G(−s) ds in closed form, which
  // depends only on which edges the node lies on.
  for (int side_j = 0; side_j < 3; ++side_j) {
    for (int side_i = 0; side_i < 3; ++side_i) {
      const double left = side_i > 0 ? 0.5 * h1 : 0.0;
      const double right = side_i < 2 ? 0.5 * h1 : 0.0;
      const double down = side_j > 0 ? 0.5 * h2 : 0.0;
      const double up = side_j < 2 ? 0.5 * h2 : 0.0;
      const double s1 = corner_integral(right, up) + corner_integral(right, down) -
                        corner_integral(left, up) - corner_integral(left, down);
      const double s2 = corner_integral(up, right) + corner_integral(up, left) -
                        corner_integral(down, right) - corner_integral(down, left);
      own_cell_[static_cast<std::size_t>(3 * side_j + side_i)] = {-s1 / (2.0 * std::numbers::pi),
                                                                  -s2 / (2.0 * std::numbers::pi)};
    }
  }
}

HodgeDecomposition natural_hodge_decomposition(const FieldGrid& grid,
                                               const GridVectorField& field) {
  return NaturalHodge(grid).decompose(field);
}

HodgeDecomposition NaturalHodge::decompose(const GridVectorField& field) const {
  const FieldGrid& grid = grid_;
  const Eigen::VectorXd divergence = grid_divergence(grid, field);
  const Eigen::VectorXd curl = grid_curl(grid, field);
  const int n1 = grid.points1;
  const int n2 = grid.points2;
  const double h1 = spacing(grid.r1, n1);
  const double h2 = spacing(grid.r2, n2);
  // One complex transform carries both sources, weighted by their trapezoid cells:
  // z = w·div + i w·curl. The kernels are real, so Re and Im of each product's inverse are the
  // two sums.
  // The arrays are left uninitialised and filled by the parallel loops.
  Eigen::VectorXcd sources(kernel_1_.size());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < p2_; ++j) {
    std::complex<double>* row = sources.data() + static_cast<std::size_t>(j) * p1_;
    const int filled = j < n2 ? n1 : 0;
    for (int i = 0; i < filled; ++i) {
      const int k = j * n1 + i;
      const double weight = trapezoid(i, n1, h1) * trapezoid(j, n2, h2);
      row[i] = weight * std::complex<double>(divergence(k), curl(k));
    }
    std::fill(row + filled, row + p1_, std::complex<double>(0.0));
  }
  transform(sources.data(), p1_, p2_, n2, false);
  // The products, the first kernel's in place of the sources.
  const double normalisation = 1.0 / (static_cast<double>(p1_) * p2_);
  Eigen::VectorXcd& sums_1 = sources;
  Eigen::VectorXcd sums_2(sources.size());
#pragma omp parallel for schedule(static)
  for (Eigen::Index k = 0; k < sources.size(); ++k) {
    const std::complex<double> source = sources(k) * normalisation;
    sums_1(k) = kernel_1_(k) * source;
    sums_2(k) = kernel_2_(k) * source;
  }
  transform(sums_1.data(), p1_, p2_, n2, true);
  transform(sums_2.data(), p1_, p2_, n2, true);

  HodgeDecomposition out;
  for (GridVectorField* part : {&out.curl_free, &out.divergence_free, &out.harmonic}) {
    part->u.resize(grid.size());
    part->v.resize(grid.size());
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < grid.size(); ++k) {
    const int i = k % n1;
    const int j = k / n1;
    const Eigen::Index at = static_cast<Eigen::Index>(j) * p1_ + i;
    const std::complex<double> sum_1 = sums_1(at);
    const std::complex<double> sum_2 = sums_2(at);
    double d1 = sum_1.real();
    double d2 = sum_2.real();
    double q1 = sum_1.imag();
    double q2 = sum_2.imag();
    const auto [own_1, own_2] =
        own_cell_[static_cast<std::size_t>(3 * edge_side(j, n2) + edge_side(i, n1))];
    d1 += own_1 * divergence(k);
    d2 += own_2 * divergence(k);
    q1 += own_1 * curl(k);
    q2 += own_2 * curl(k);
    out.curl_free.u(k) = d1;
    out.curl_free.v(k) = d2;
    // r = (∂ψ/∂r₂, −∂ψ/∂r₁) with ψ = −G ∗ curl, so r = (−q₂, q₁), q = ∇(G ∗ curl).
    out.divergence_free.u(k) = -q2;
    out.divergence_free.v(k) = q1;
  }
  out.harmonic.u = field.u - out.curl_free.u - out.divergence_free.u;
  out.harmonic.v = field.v - out.curl_free.v - out.divergence_free.v;
  return out;
}

Eigen::VectorXd neumann_potential(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  const int n1 = grid.points1;
  const int n2 = grid.points2;
  const double h1 = spacing(grid.r1, n1);
  const double h2 = spacing(grid.r2, n2);
  const int n = grid.size();
  // Bilinear elements on the cells; 2 × 2 Gauss points integrate K and f exactly.
  const double g = 0.5 / std::sqrt(3.0);
  const std::array<double, 2> gauss{0.5 - g, 0.5 + g};
  const double quarter = 0.25 * h1 * h2;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(16) * (n1 - 1) * (n2 - 1));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int j = 0; j + 1 < n2; ++j) {
    for (int i = 0; i + 1 < n1; ++i) {
      const std::array<int, 4> node{j * n1 + i, j * n1 + i + 1, (j + 1) * n1 + i,
                                    (j + 1) * n1 + i + 1};
      for (double xi : gauss) {
        for (double eta : gauss) {
          const std::array<double, 4> shape{(1 - xi) * (1 - eta), xi * (1 - eta), (1 - xi) * eta,
                                            xi * eta};
          const std::array<double, 4> dx{-(1 - eta) / h1, (1 - eta) / h1, -eta / h1, eta / h1};
          const std::array<double, 4> dy{-(1 - xi) / h2, -xi / h2, (1 - xi) / h2, xi / h2};
          double u = 0.0;
          double v = 0.0;
          for (std::size_t c = 0; c < 4; ++c) {
            u += shape[c] * field.u(node[c]);
            v += shape[c] * field.v(node[c]);
          }
          for (std::size_t a = 0; a < 4; ++a) {
            rhs(node[a]) += quarter * (u * dx[a] + v * dy[a]);
            for (std::size_t b = 0; b < 4; ++b) {
              triplets.emplace_back(node[a], node[b], quarter * (dx[a] * dx[b] + dy[a] * dy[b]));
            }
          }
        }
      }
    }
  }
  // The constant is free: pin node 0 (the right-hand side sums to zero, so the rest is exact).
  std::vector<Eigen::Triplet<double>> pinned;
  pinned.reserve(triplets.size());
  for (const auto& t : triplets) {
    if (t.row() != 0 && t.col() != 0) pinned.push_back(t);
  }
  pinned.emplace_back(0, 0, 1.0);
  rhs(0) = 0.0;
  Eigen::SparseMatrix<double> stiffness(n, n);
  stiffness.setFromTriplets(pinned.begin(), pinned.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(stiffness);
  if (solver.info() != Eigen::Success) {
    throw ComputationError("the Neumann potential's stiffness matrix could not be factorised");
  }
  Eigen::VectorXd potential = solver.solve(rhs);
  const Eigen::Vector2d centre(0.5 * (grid.r1[0] + grid.r1[1]), 0.5 * (grid.r2[0] + grid.r2[1]));
  potential.array() -= grid_interpolate(grid, potential, centre);
  return potential;
}

ConnectionRows connection_rows(const Field& field) {
  ConnectionRows rows;
  const auto n = static_cast<Eigen::Index>(field.points.size());
  for (auto& row : rows) {
    row.u.resize(n);
    row.v.resize(n);
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& a = field.points[static_cast<std::size_t>(k)].connection;
    for (std::size_t c = 0; c < 3; ++c) {
      rows[c].u(k) = a(static_cast<Eigen::Index>(c), 0);
      rows[c].v(k) = a(static_cast<Eigen::Index>(c), 1);
    }
  }
  return rows;
}

std::array<DecompositionShares, 3> connection_shares(const Field& field) {
  const ConnectionRows rows = connection_rows(field);
  const NaturalHodge decomposition(field.grid);
  std::array<DecompositionShares, 3> shares;
  for (std::size_t c = 0; c < 3; ++c) {
    const double norm = grid_l2_norm(field.grid, rows[c]);
    shares[c].norm = norm;
    if (!(norm > 0.0)) continue;
    const HodgeDecomposition parts = decomposition.decompose(rows[c]);
    shares[c].curl_free = grid_l2_norm(field.grid, parts.curl_free) / norm;
    shares[c].divergence_free = grid_l2_norm(field.grid, parts.divergence_free) / norm;
    shares[c].harmonic = grid_l2_norm(field.grid, parts.harmonic) / norm;
  }
  return shares;
}

double grid_interpolate(const FieldGrid& grid, const Eigen::VectorXd& values,
                        const Eigen::Vector2d& r, Eigen::Vector2d* gradient) {
  if (grid.points1 < 2 || grid.points2 < 2 || values.size() != grid.size()) {
    throw InputError("interpolation needs 2 points per axis and one value per node");
  }
  const auto [i, s] = locate_cell(r.x(), grid.r1, grid.points1);
  const auto [j, t] = locate_cell(r.y(), grid.r2, grid.points2);
  const auto wi = cubic_weights(s);
  const auto wj = cubic_weights(t);
  const auto si = cubic_weight_slopes(s);
  const auto sj = cubic_weight_slopes(t);
  // A tap one node beyond an edge is Keys' extrapolation 3f₀ − 3f₁ + f₂ (keeps the third-order
  // accuracy and the one-sided slope there); with 2 points per axis, the edge value.
  const auto along2 = [&](int ii, int jj) {
    const int n = grid.points2;
    const auto at = [&](int j2) { return values(j2 * grid.points1 + ii); };
    if (n < 3) return at(std::clamp(jj, 0, n - 1));
    if (jj < 0) return 3.0 * at(0) - 3.0 * at(1) + at(2);
    if (jj >= n) return 3.0 * at(n - 1) - 3.0 * at(n - 2) + at(n - 3);
    return at(jj);
  };
  const auto node = [&](int ii, int jj) {
    const int n = grid.points1;
    if (n < 3) return along2(std::clamp(ii, 0, n - 1), jj);
    if (ii < 0) return 3.0 * along2(0, jj) - 3.0 * along2(1, jj) + along2(2, jj);
    if (ii >= n) return 3.0 * along2(n - 1, jj) - 3.0 * along2(n - 2, jj) + along2(n - 3, jj);
    return along2(ii, jj);
  };
  double value = 0.0;
  double g1 = 0.0;
  double g2 = 0.0;
  for (std::size_t b = 0; b < 4; ++b) {
    const int jj = j - 1 + static_cast<int>(b);
    for (std::size_t a = 0; a < 4; ++a) {
      const int ii = i - 1 + static_cast<int>(a);
      const double f = node(ii, jj);
      value += wi[a] * wj[b] * f;
      g1 += si[a] * wj[b] * f;
      g2 += wi[a] * sj[b] * f;
    }
  }
  if (gradient != nullptr) {
    const bool inside1 = r.x() >= grid.r1[0] && r.x() <= grid.r1[1];
    const bool inside2 = r.y() >= grid.r2[0] && r.y() <= grid.r2[1];
    *gradient = {inside1 ? g1 / spacing(grid.r1, grid.points1) : 0.0,
                 inside2 ? g2 / spacing(grid.r2, grid.points2) : 0.0};
  }
  return value;
}

}  // namespace undulate::mechanics
