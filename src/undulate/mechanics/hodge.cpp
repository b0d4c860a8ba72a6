#include "undulate/mechanics/hodge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <span>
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

// ∂f/∂r₁ (axis 0) or ∂f/∂r₂ (axis 1) times `sign` at the nodes of grid row j, added to
// out[0 … points1): central differences inside, second-order one-sided at the edges.
void add_derivative_row(const FieldGrid& grid, const Eigen::VectorXd& f, int j, int axis,
                        double sign, double* out) {
  const int n1 = grid.points1;
  const double* row = f.data() + static_cast<std::ptrdiff_t>(j) * n1;
  if (axis == 0) {
    const double h = spacing(grid.r1, n1);
    out[0] += sign * ((-3.0 * row[0] + 4.0 * row[1] - row[2]) / (2.0 * h));
    for (int i = 1; i + 1 < n1; ++i) out[i] += sign * ((row[i + 1] - row[i - 1]) / (2.0 * h));
    out[n1 - 1] += sign * ((3.0 * row[n1 - 1] - 4.0 * row[n1 - 2] + row[n1 - 3]) / (2.0 * h));
    return;
  }
  const int n2 = grid.points2;
  const double h = spacing(grid.r2, n2);
  const auto at = [&](int offset) { return row + static_cast<std::ptrdiff_t>(offset) * n1; };
  if (j == 0) {
    const double *a = at(0), *b = at(1), *c = at(2);
    for (int i = 0; i < n1; ++i) out[i] += sign * ((-3.0 * a[i] + 4.0 * b[i] - c[i]) / (2.0 * h));
  } else if (j == n2 - 1) {
    const double *a = at(0), *b = at(-1), *c = at(-2);
    for (int i = 0; i < n1; ++i) out[i] += sign * ((3.0 * a[i] - 4.0 * b[i] + c[i]) / (2.0 * h));
  } else {
    const double *a = at(1), *b = at(-1);
    for (int i = 0; i < n1; ++i) out[i] += sign * ((a[i] - b[i]) / (2.0 * h));
  }
}

// Grid row j of ∇·V into out[0 … points1).
void divergence_row(const FieldGrid& grid, const GridVectorField& field, int j, double* out) {
  std::fill_n(out, grid.points1, 0.0);
  add_derivative_row(grid, field.u, j, 0, 1.0, out);
  add_derivative_row(grid, field.v, j, 1, 1.0, out);
}

// Grid row j of ∇×V into out[0 … points1).
void curl_row(const FieldGrid& grid, const GridVectorField& field, int j, double* out) {
  std::fill_n(out, grid.points1, 0.0);
  add_derivative_row(grid, field.v, j, 0, 1.0, out);
  add_derivative_row(grid, field.u, j, 1, -1.0, out);
}

// One thread's transforms (Eigen's FFT, unscaled) and line buffers for the 2-D transforms below:
// a p1 × p2 periodic array stored row-major, transformed along its rows, then along its columns
// kColumns at a time (each row's kColumns values lie in one or two cache lines).
constexpr int kColumns = 4;
struct LineTransforms {
  explicit LineTransforms(int length) {
    fft.SetFlag(Eigen::FFT<double>::Unscaled);
    for (auto* lines : {&in, &out, &back}) {
      for (auto& line : *lines) line.resize(static_cast<std::size_t>(length));
    }
  }
  // Columns first … first + count − 1 of the `stored` rows at `values` (row stride p1) into
  // in[0 … count), the rows from `stored` to p2 zero.
  void gather(const std::complex<double>* values, int p1, int stored, int p2, int first,
              int count) {
    for (int k = 0; k < stored; ++k) {
      const std::complex<double>* at = values + static_cast<std::size_t>(k) * p1 + first;
      for (int c = 0; c < count; ++c) in[c][static_cast<std::size_t>(k)] = at[c];
    }
    for (int c = 0; c < count; ++c) std::fill(in[c].begin() + stored, in[c].begin() + p2, 0.0);
  }
  using Lines = std::array<std::vector<std::complex<double>>, kColumns>;
  // The first `stored` values of lines[0 … count) back into those columns.
  static void scatter(const Lines& lines, std::complex<double>* values, int p1, int stored,
                      int first, int count) {
    for (int k = 0; k < stored; ++k) {
      std::complex<double>* at = values + static_cast<std::size_t>(k) * p1 + first;
      for (int c = 0; c < count; ++c) at[c] = lines[c][static_cast<std::size_t>(k)];
    }
  }
  Eigen::FFT<double> fft;
  Lines in, out, back;
};

}  // namespace

Eigen::VectorXd grid_divergence(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  Eigen::VectorXd out(grid.size());
  for (int j = 0; j < grid.points2; ++j)
    divergence_row(grid, field, j, out.data() + j * grid.points1);
  return out;
}

Eigen::VectorXd grid_curl(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  Eigen::VectorXd out(grid.size());
  for (int j = 0; j < grid.points2; ++j) curl_row(grid, field, j, out.data() + j * grid.points1);
  return out;
}

GridVectorField grid_gradient(const FieldGrid& grid, const Eigen::VectorXd& values) {
  check(grid, nullptr, &values);
  GridVectorField out{Eigen::VectorXd::Zero(grid.size()), Eigen::VectorXd::Zero(grid.size())};
  for (int j = 0; j < grid.points2; ++j) {
    add_derivative_row(grid, values, j, 0, 1.0, out.u.data() + j * grid.points1);
    add_derivative_row(grid, values, j, 1, 1.0, out.v.data() + j * grid.points1);
  }
  return out;
}

double grid_l2_norm(const FieldGrid& grid, const GridVectorField& field) {
  check(grid, &field, nullptr);
  const int n1 = grid.points1;
  const double h1 = spacing(grid.r1, n1);
  const double h2 = spacing(grid.r2, grid.points2);
  // By rows: the inner sums have unit weights inside, half ones at the ends.
  double sum = 0.0;
  for (int j = 0; j < grid.points2; ++j) {
    const double* u = field.u.data() + j * n1;
    const double* v = field.v.data() + j * n1;
    double inside = 0.0;
    for (int i = 1; i + 1 < n1; ++i) inside += u[i] * u[i] + v[i] * v[i];
    const double ends = u[0] * u[0] + v[0] * v[0] + u[n1 - 1] * u[n1 - 1] + v[n1 - 1] * v[n1 - 1];
    sum += trapezoid(j, grid.points2, h2) * h1 * (inside + 0.5 * ends);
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
  // Both the fill and the row transforms go row by row; the split reads mirrored columns, so it
  // waits for every column's transform. The kernels are kept column by column (the column
  // transforms of decompose read them so).
  Eigen::VectorXcd kernels(static_cast<Eigen::Index>(p1_) * p2_);
  kernel_1_.resize(kernels.size());
  kernel_2_.resize(kernels.size());
  const int p1 = p1_;
  const int p2 = p2_;
#pragma omp parallel
  {
    LineTransforms lines(std::max(p1, p2));
#pragma omp for schedule(static)
    for (int j = 0; j < p2; ++j) {
      // Row j holds the offsets dj = j and, past the middle, dj = j − p2 (likewise along i).
      const int dj = j < n2 ? j : j - p2;
      std::vector<std::complex<double>>& row = lines.in[0];
      for (int i = 0; i < p1; ++i) {
        const int di = i < n1 ? i : i - p1;
        if ((di == 0 && dj == 0) || di <= -n1 || dj <= -n2) {
          row[static_cast<std::size_t>(i)] = 0.0;
          continue;
        }
        const double x = di * h1;
        const double y = dj * h2;
        const double scale = 1.0 / (2.0 * std::numbers::pi * (x * x + y * y));
        row[static_cast<std::size_t>(i)] = {x * scale, y * scale};
      }
      lines.fft.fwd(kernels.data() + static_cast<std::size_t>(j) * p1, row.data(), p1);
    }
#pragma omp for schedule(static)
    for (int first = 0; first < p1; first += kColumns) {
      const int count = std::min(kColumns, p1 - first);
      lines.gather(kernels.data(), p1, p2, p2, first, count);
      for (int c = 0; c < count; ++c) lines.fft.fwd(lines.out[c].data(), lines.in[c].data(), p2);
      LineTransforms::scatter(lines.out, kernels.data(), p1, p2, first, count);
    }
#pragma omp for schedule(static)
    for (int i = 0; i < p1; ++i) {
      const int mirrored_i = (p1 - i) % p1;
      for (int j = 0; j < p2; ++j) {
        const int mirrored_j = (p2 - j) % p2;
        const std::complex<double> z = kernels(static_cast<Eigen::Index>(j) * p1 + i);
        const std::complex<double> mirrored =
            std::conj(kernels(static_cast<Eigen::Index>(mirrored_j) * p1 + mirrored_i));
        const Eigen::Index at = static_cast<Eigen::Index>(i) * p2 + j;
        kernel_1_(at) = 0.5 * (z + mirrored);
        kernel_2_(at) = std::complex<double>(0.0, -0.5) * (z - mirrored);
      }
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
  const GridVectorField* const one = &field;
  return std::move(decompose_each({&one, 1}).front());
}

std::vector<HodgeDecomposition> NaturalHodge::decompose(
    const std::vector<GridVectorField>& fields) const {
  std::vector<const GridVectorField*> each;
  for (const auto& field : fields) each.push_back(&field);
  return decompose_each(each);
}

std::vector<HodgeDecomposition> NaturalHodge::decompose_each(
    std::span<const GridVectorField* const> fields) const {
  const FieldGrid& grid = grid_;
  for (const GridVectorField* field : fields) check(grid, field, nullptr);
  const int n1 = grid.points1;
  const int n2 = grid.points2;
  const int p1 = p1_;
  const int p2 = p2_;
  const double h1 = spacing(grid.r1, n1);
  const double h2 = spacing(grid.r2, n2);
  // Per field, one complex transform carries both sources, weighted by their trapezoid cells:
  // z = w·div + i w·curl. The kernels are real, so Re and Im of each product's inverse are the
  // two sums. Only the first n2 rows of the p1 × p2 period hold sources, and only they are
  // wanted back: n2 rows of p1 in `sums_1` (first the sources, replaced column by column by the
  // first kernel's sums) and `sums_2`, left uninitialised and filled by the parallel loops. The
  // fields take turns within one parallel region.
  const Eigen::Index plane = static_cast<Eigen::Index>(n2) * p1;
  Eigen::VectorXd divergence(grid.size());
  Eigen::VectorXd curl(grid.size());
  Eigen::VectorXcd sums_1(plane), sums_2(plane);
  std::vector<HodgeDecomposition> out(fields.size());
  for (auto& parts : out) {
    for (GridVectorField* part : {&parts.curl_free, &parts.divergence_free, &parts.harmonic}) {
      part->u.resize(grid.size());
      part->v.resize(grid.size());
    }
  }
  const double normalisation = 1.0 / (static_cast<double>(p1) * p2);
  const int groups = (p1 + kColumns - 1) / kColumns;
#pragma omp parallel
  {
    LineTransforms lines(std::max(p1, p2));
    for (std::size_t f = 0; f < fields.size(); ++f) {
      // Each row's divergence and curl, its weighted sources, transformed along the row.
#pragma omp for schedule(static)
      for (int j = 0; j < n2; ++j) {
        double* row_divergence = divergence.data() + j * n1;
        double* row_curl = curl.data() + j * n1;
        divergence_row(grid, *fields[f], j, row_divergence);
        curl_row(grid, *fields[f], j, row_curl);
        std::vector<std::complex<double>>& row = lines.in[0];
        for (int i = 0; i < n1; ++i) {
          const double weight = trapezoid(i, n1, h1) * trapezoid(j, n2, h2);
          row[static_cast<std::size_t>(i)] =
              weight * std::complex<double>(row_divergence[i], row_curl[i]);
        }
        std::fill(row.begin() + n1, row.begin() + p1, 0.0);
        lines.fft.fwd(sums_1.data() + j * p1, row.data(), p1);
      }
      // Along each column: the forward transform, the two kernels' products and back, the column
      // never leaving the thread.
#pragma omp for schedule(static)
      for (int group = 0; group < groups; ++group) {
        const int first = group * kColumns;
        const int count = std::min(kColumns, p1 - first);
        lines.gather(sums_1.data(), p1, n2, p2, first, count);
        for (int c = 0; c < count; ++c) lines.fft.fwd(lines.out[c].data(), lines.in[c].data(), p2);
        for (auto [kernel, sums] :
             {std::pair{&kernel_1_, &sums_1}, std::pair{&kernel_2_, &sums_2}}) {
          for (int c = 0; c < count; ++c) {
            const std::complex<double>* column =
                kernel->data() + static_cast<std::size_t>(first + c) * p2;
            const std::complex<double>* spectrum = lines.out[c].data();
            std::complex<double>* product = lines.in[c].data();
            for (int k = 0; k < p2; ++k) product[k] = column[k] * (spectrum[k] * normalisation);
            lines.fft.inv(lines.back[c].data(), product, p2);
          }
          LineTransforms::scatter(lines.back, sums->data(), p1, n2, first, count);
        }
      }
      // Back along each row; then the parts at its nodes.
#pragma omp for schedule(static)
      for (int j = 0; j < n2; ++j) {
        const Eigen::Index at = static_cast<Eigen::Index>(j) * p1;
        lines.fft.inv(lines.out[0].data(), sums_1.data() + at, p1);
        lines.fft.inv(lines.out[1].data(), sums_2.data() + at, p1);
        const GridVectorField& field = *fields[f];
        HodgeDecomposition& parts = out[f];
        for (int i = 0; i < n1; ++i) {
          const int k = j * n1 + i;
          const std::complex<double> sum_1 = lines.out[0][static_cast<std::size_t>(i)];
          const std::complex<double> sum_2 = lines.out[1][static_cast<std::size_t>(i)];
          const auto [own_1, own_2] =
              own_cell_[static_cast<std::size_t>(3 * edge_side(j, n2) + edge_side(i, n1))];
          const double d1 = sum_1.real() + own_1 * divergence(k);
          const double d2 = sum_2.real() + own_2 * divergence(k);
          const double q1 = sum_1.imag() + own_1 * curl(k);
          const double q2 = sum_2.imag() + own_2 * curl(k);
          // r = (∂ψ/∂r₂, −∂ψ/∂r₁) with ψ = −G ∗ curl, so r = (−q₂, q₁), q = ∇(G ∗ curl).
          const double r1 = -q2;
          const double r2 = q1;
          parts.curl_free.u(k) = d1;
          parts.curl_free.v(k) = d2;
          parts.divergence_free.u(k) = r1;
          parts.divergence_free.v(k) = r2;
          parts.harmonic.u(k) = field.u(k) - d1 - r1;
          parts.harmonic.v(k) = field.v(k) - d2 - r2;
        }
      }
    }
  }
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
  ConnectionRows rows = connection_rows(field);
  std::array<DecompositionShares, 3> shares;
  std::vector<GridVectorField> nonzero;
  std::vector<std::size_t> which;
  for (std::size_t c = 0; c < 3; ++c) {
    shares[c].norm = grid_l2_norm(field.grid, rows[c]);
    if (!(shares[c].norm > 0.0)) continue;
    nonzero.push_back(std::move(rows[c]));
    which.push_back(c);
  }
  if (nonzero.empty()) return shares;
  const std::vector<HodgeDecomposition> parts = NaturalHodge(field.grid).decompose(nonzero);
  for (std::size_t at = 0; at < which.size(); ++at) {
    DecompositionShares& share = shares[which[at]];
    share.curl_free = grid_l2_norm(field.grid, parts[at].curl_free) / share.norm;
    share.divergence_free = grid_l2_norm(field.grid, parts[at].divergence_free) / share.norm;
    share.harmonic = grid_l2_norm(field.grid, parts[at].harmonic) / share.norm;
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
