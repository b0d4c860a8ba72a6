#include "undulate/kinematics/wave.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "undulate/core/error.hpp"
#include "undulate/kinematics/spectral.hpp"

namespace undulate::kinematics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Φ_j(s) = ∫₀ˢ B_j, with B₁ = (1 − cos ωs)/ω and B₂ = sin(ωs)/ω.
Eigen::Vector2d double_integral(double s, double omega) {
  return {s / omega - std::sin(omega * s) / (omega * omega),
          (1.0 - std::cos(omega * s)) / (omega * omega)};
}

// Least-squares fits of θ̄_c = θ₀ + w₁ B̄₁(c) + w₂ B̄₂(c) to one frame's chord angles after
// another, keeping the rows (1, B̄₁, B̄₂) and their factored normal matrix while the chords' arc
// intervals and ξ stay the same (analyze's frames share them).
class ChordFitter {
 public:
  // w, and the sum of squared residuals in `residual`.
  Eigen::Vector2d fit(const ChordAngles& chords, double xi, double* residual = nullptr) {
    use_intervals(chords, xi);
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (Eigen::Index c = 0; c < chords.angle.size(); ++c) {
      rhs += rows_.col(c) * chords.angle(c);
      total += chords.angle(c) * chords.angle(c);
    }
    const Eigen::Vector3d solution = normal_.solve(rhs);
    if (residual != nullptr) *residual = std::max(total - solution.dot(rhs), 0.0);
    return solution.tail<2>();
  }

 private:
  void use_intervals(const ChordAngles& chords, double xi) {
    if (xi == xi_ && chords.s_start.size() == s_start_.size() && chords.s_start == s_start_ &&
        chords.s_end == s_end_) {
      return;
    }
    const double omega = kTwoPi * xi;
    rows_.resize(3, chords.angle.size());
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    // Chords of a midline share their ends: Φ at one chord's end is Φ at the next one's start.
    double end_s = 0.0;
    Eigen::Vector2d end_integral = Eigen::Vector2d::Zero();
    for (Eigen::Index c = 0; c < chords.angle.size(); ++c) {
      const double a = chords.s_start(c), b = chords.s_end(c);
      const Eigen::Vector2d start_integral =
          c > 0 && a == end_s ? end_integral : double_integral(a, omega);
      end_s = b;
      end_integral = double_integral(b, omega);
      const Eigen::Vector2d mean_basis = (end_integral - start_integral) / std::max(b - a, 1e-12);
      rows_.col(c) = Eigen::Vector3d(1.0, mean_basis.x(), mean_basis.y());
      normal.noalias() += rows_.col(c) * rows_.col(c).transpose();
    }
    normal_.compute(normal);
    s_start_ = chords.s_start;
    s_end_ = chords.s_end;
    xi_ = xi;
  }

  Eigen::VectorXd s_start_, s_end_;
  double xi_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3Xd rows_;
  Eigen::LDLT<Eigen::Matrix3d> normal_;
};

// `coarse` maps the grid's ξ values to their costs (all at once, so that they may be computed
// together); `fine` is one cost.
template <class Grid, class Cost>
double minimise_xi(const Grid& coarse, const Cost& fine, const WaveFitOptions& options) {
  std::vector<double> grid;
  for (double xi = options.xi_min; xi <= options.xi_max + 1e-12; xi += options.xi_step) {
    grid.push_back(xi);
  }
  const std::vector<double> costs = coarse(grid);
  double best = options.xi_min;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < grid.size(); ++k) {
    if (costs[k] < best_cost) {
      best_cost = costs[k];
      best = grid[k];
    }
  }
  // Golden section on [best − step, best + step].
  double lo = std::max(options.xi_min, best - 2 * options.xi_step);
  double hi = std::min(options.xi_max, best + 2 * options.xi_step);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double f1 = fine(x1), f2 = fine(x2);
  while (hi - lo > 1e-4) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = fine(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = fine(x2);
    }
  }
  return 0.5 * (lo + hi);
}

// Products with these 2 × samples bases are matrix–vector products or coefficient-based
// (lazyProduct): as blocked products over 10⁴ frames, Eigen would run them on its own threads,
// which busy-wait for each other on a loaded machine.
Eigen::Matrix2Xd basis(const Eigen::VectorXd& s, double xi) {
  Eigen::Matrix2Xd b(2, s.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    b(0, k) = std::sin(kTwoPi * xi * s(k));
    b(1, k) = std::cos(kTwoPi * xi * s(k));
  }
  return b;
}

// κ Bᵀ (frames × 2), one column per basis row.
Eigen::MatrixX2d basis_projections(const Eigen::MatrixXd& kappa, const Eigen::Matrix2Xd& b) {
  Eigen::MatrixX2d projections(kappa.rows(), 2);
  for (Eigen::Index j = 0; j < 2; ++j) projections.col(j).noalias() = kappa * b.row(j).transpose();
  return projections;
}

}  // namespace

ChordAngles chord_angles(const Midline& midline) {
  const auto n = midline.points.cols() - 1;
  ChordAngles out;
  out.s_start = midline.s.head(n);
  out.s_end = midline.s.tail(n);
  out.angle.resize(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    // Tangent toward the head: from point c+1 to point c.
    const Eigen::Vector2d d = midline.points.col(c) - midline.points.col(c + 1);
    double a = std::atan2(d.y(), d.x());
    if (c > 0) a = out.angle(c - 1) + std::remainder(a - out.angle(c - 1), kTwoPi);
    out.angle(c) = a;
  }
  return out;
}

Eigen::Vector2d fit_shape_to_chords(const ChordAngles& chords, double xi, double* residual) {
  return ChordFitter().fit(chords, xi, residual);
}

namespace {

constexpr int kSubsteps = 3;

// What body_points needs that depends on the marker positions and ξ only: each marker
// interval's substep length, B₁ and B₂ at its substep midpoints (once per fit, not per step), and
// their steps from the previous midpoint (from 0 at s = 0 for the first).
struct SubstepBasis {
  Eigen::VectorXd h;
  Eigen::VectorXd b1;
  Eigen::VectorXd b2;
  Eigen::VectorXd step1;
  Eigen::VectorXd step2;
};

SubstepBasis substep_basis(const Eigen::VectorXd& s, double xi) {
  const double omega = kTwoPi * xi;
  const auto n = s.size();
  const auto m = kSubsteps * n;
  SubstepBasis basis{Eigen::VectorXd(n), Eigen::VectorXd(m), Eigen::VectorXd(m), Eigen::VectorXd(m),
                     Eigen::VectorXd(m)};
  double previous = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = (s(i) - previous) / kSubsteps;
    basis.h(i) = h;
    for (int k = 0; k < kSubsteps; ++k) {
      const double u = previous + (k + 0.5) * h;
      basis.b1(kSubsteps * i + k) = (1.0 - std::cos(omega * u)) / omega;
      basis.b2(kSubsteps * i + k) = std::sin(omega * u) / omega;
    }
    previous = s(i);
  }
  basis.step1(0) = basis.b1(0);
  basis.step2(0) = basis.b2(0);
  basis.step1.tail(m - 1) = basis.b1.tail(m - 1) - basis.b1.head(m - 1);
  basis.step2.tail(m - 1) = basis.b2.tail(m - 1) - basis.b2.head(m - 1);
  return basis;
}

// Steps of the body angle up to this size are turned by their Taylor polynomials, below.
constexpr double kSmallStep = 0.25;

// cos x and sin x for |x| ≤ kSmallStep by their Taylor polynomials to x¹² and x¹¹: the first
// terms left out, x¹⁴/14! and x¹³/13!, are below 1e-17 of the result there.
Eigen::Vector2d small_angle_cos_sin(double x) {
  const double x2 = x * x;
  const double cosine =
      1.0 + x2 * (-1.0 / 2 +
                  x2 * (1.0 / 24 +
                        x2 * (-1.0 / 720 + x2 * (1.0 / 40320 +
                                                 x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600))))));
  const double sine =
      x * (1.0 + x2 * (-1.0 / 6 +
                       x2 * (1.0 / 120 +
                             x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800))))));
  return {cosine, sine};
}

// Body points c(s_i) and ∂c/∂w_j for unit length and heading, by the midpoint rule with
// kSubsteps steps per marker interval. cos φ and sin φ at each midpoint by angle addition from the
// previous one, φ turning by w·(B − B_previous) (sincos of φ itself after a step over
// kSmallStep): the rounding of the rotations adds up to a few 1e-15 over a body.
void body_points(const SubstepBasis& basis, const Eigen::Vector2d& w, Eigen::Matrix2Xd& c,
                 Eigen::Matrix2Xd& dc1, Eigen::Matrix2Xd& dc2) {
  const auto n = basis.h.size();
  c.resize(2, n);
  dc1.resize(2, n);
  dc2.resize(2, n);
  Eigen::Vector2d p = Eigen::Vector2d::Zero(), d1 = Eigen::Vector2d::Zero(),
                  d2 = Eigen::Vector2d::Zero();
  double cp = 1.0, sp = 0.0;  // φ = 0 at s = 0
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = basis.h(i);
    for (int k = 0; k < kSubsteps; ++k) {
      const Eigen::Index j = kSubsteps * i + k;
      const double b1 = basis.b1(j);
      const double b2 = basis.b2(j);
      const double step = w.x() * basis.step1(j) + w.y() * basis.step2(j);
      if (std::abs(step) <= kSmallStep) {
        const Eigen::Vector2d turn = small_angle_cos_sin(step);
        const double turned_cp = cp * turn.x() - sp * turn.y();
        sp = sp * turn.x() + cp * turn.y();
        cp = turned_cp;
      } else {
        const double phi = w.x() * b1 + w.y() * b2;
        cp = std::cos(phi);
        sp = std::sin(phi);
      }
      p -= h * Eigen::Vector2d(cp, sp);
      d1 -= h * b1 * Eigen::Vector2d(-sp, cp);
      d2 -= h * b2 * Eigen::Vector2d(-sp, cp);
    }
    c.col(i) = p;
    dc1.col(i) = d1;
    dc2.col(i) = d2;
  }
}

// The componentwise median of chord fits `fits` over frames t − 3 … t + 3 (those that exist).
Eigen::Vector2d window_median(const std::vector<Eigen::Vector2d>& fits, std::size_t from,
                              std::size_t t) {
  constexpr std::size_t kHalfWindow = 3;
  const std::size_t first = t >= kHalfWindow ? t - kHalfWindow : 0;
  const std::size_t last = std::min(from + fits.size(), t + kHalfWindow + 1);
  std::array<double, 2 * kHalfWindow + 1> w1{}, w2{};
  std::size_t count = 0;
  for (std::size_t k = first; k < last; ++k, ++count) {
    w1[count] = fits[k - from].x();
    w2[count] = fits[k - from].y();
  }
  auto median = [count](auto& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(count / 2),
                     v.begin() + static_cast<long>(count));
    return v[count / 2];
  };
  return {median(w1), median(w2)};
}

// Starting shape for frame t: the componentwise median of the chord fits at ξ over frames
// t − 3 … t + 3 (robust to the heavy-tailed chord-angle noise of single frames).
Eigen::Vector2d robust_start(const std::vector<FramePoints>& frames, std::size_t t, double xi,
                             ChordFitter& chord_fitter) {
  constexpr std::size_t kHalfWindow = 3;
  const std::size_t from = t >= kHalfWindow ? t - kHalfWindow : 0;
  const std::size_t to = std::min(frames.size(), t + kHalfWindow + 1);
  std::vector<Eigen::Vector2d> fits;
  for (std::size_t k = from; k < to; ++k) fits.push_back(chord_fitter.fit(frames[k].chords, xi));
  return window_median(fits, from, t);
}

// Damped Gauss–Newton fits of the curvature-basis body to one frame's markers after another,
// keeping the buffers, and the substep basis while the frames share s and ξ, from fit to fit.
class PointFitter {
 public:
  // Unknowns p₀, θ₀, L, w, from the head point, the head-to-tail direction, the polyline length
  // and `start`; returns w, and the sum of squared residuals in `residual`.
  Eigen::Vector2d fit(const Eigen::Matrix2Xd& points, const Eigen::VectorXd& s, double xi,
                      const Eigen::Vector2d& start, double* residual = nullptr) {
    use_basis(s, xi);
    const auto n = points.cols();
    const Eigen::Vector2d axis = points.col(0) - points.col(n - 1);
    double length = 0.0;
    for (Eigen::Index i = 1; i < n; ++i) length += (points.col(i) - points.col(i - 1)).norm();
    // Heading start: rotate so the model's head-to-tail axis matches the data's.
    body_points(basis_, start, c_, dc1_, dc2_);
    const Eigen::Vector2d model_axis = -c_.col(n - 1);
    Parameters x;
    x << points.col(0), std::atan2(axis.y(), axis.x()) - std::atan2(model_axis.y(), model_axis.x()),
        length, start;
    double cost = evaluate(points, x, r_, jacobian_);
    double lambda = 1e-3;
    for (int iteration = 0; iteration < 20; ++iteration) {
      Eigen::Matrix<double, 6, 6> normal;
      Parameters gradient;
      normal_equations(jacobian_, r_, normal, gradient);
      bool improved = false;
      double decrease = 0.0;
      for (int attempt = 0; attempt < 10; ++attempt) {
        Eigen::Matrix<double, 6, 6> damped = normal;
        damped.diagonal() *= 1.0 + lambda;
        const Parameters candidate = x - damped.ldlt().solve(gradient);
        const double trial_cost = evaluate(points, candidate, trial_r_, trial_jacobian_);
        if (trial_cost < cost) {
          decrease = cost - trial_cost;
          x = candidate;
          cost = trial_cost;
          r_.swap(trial_r_);
          jacobian_.swap(trial_jacobian_);
          lambda = std::max(lambda * 0.1, 1e-9);
          improved = true;
          break;
        }
        lambda *= 10.0;
      }
      if (!improved || decrease < 1e-7 * cost) break;
    }
    if (residual != nullptr) *residual = cost;
    return x.tail<2>();
  }

 private:
  // p₀ (2), θ₀, L, w (2).
  using Parameters = Eigen::Matrix<double, 6, 1>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 6>;

  // JᵀJ and Jᵀr in one pass over the rows, from the Jacobian's structure: the columns of p₀ are
  // (1, 0) and (0, 1) at every point, so their products are n, 0 and the sums of the other
  // columns' x and y rows (and of r's).
  static void normal_equations(const Jacobian& jacobian, const Eigen::VectorXd& r,
                               Eigen::Matrix<double, 6, 6>& normal, Parameters& gradient) {
    Eigen::Matrix4d rest = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 2> sums = Eigen::Matrix<double, 4, 2>::Zero();  // x rows, y rows
    Eigen::Vector4d rest_gradient = Eigen::Vector4d::Zero();
    Eigen::Vector2d residual_sums = Eigen::Vector2d::Zero();
    for (Eigen::Index row = 0; row < jacobian.rows(); ++row) {
      const Eigen::Vector4d v = jacobian.row(row).tail<4>().transpose();
      rest.noalias() += v * v.transpose();
      sums.col(row % 2) += v;
      rest_gradient += r(row) * v;
      residual_sums(row % 2) += r(row);
    }
    normal.topLeftCorner<2, 2>() =
        static_cast<double>(jacobian.rows() / 2) * Eigen::Matrix2d::Identity();
    normal.topRightCorner<2, 4>() = sums.transpose();
    normal.bottomLeftCorner<4, 2>() = sums;
    normal.bottomRightCorner<4, 4>() = rest;
    gradient << residual_sums, rest_gradient;
  }

  void use_basis(const Eigen::VectorXd& s, double xi) {
    if (xi == xi_ && s.size() == s_.size() && s == s_) return;
    basis_ = substep_basis(s, xi);
    s_ = s;
    xi_ = xi;
  }

  double evaluate(const Eigen::Matrix2Xd& points, const Parameters& q, Eigen::VectorXd& r,
                  Jacobian& jacobian) {
    body_points(basis_, q.tail<2>(), c_, dc1_, dc2_);
    const auto n = points.cols();
    const double ct = std::cos(q(2)), st = std::sin(q(2));
    Eigen::Matrix2d rot;
    rot << ct, -st, st, ct;
    Eigen::Matrix2d drot;
    drot << -st, -ct, ct, -st;
    r.resize(2 * n);
    jacobian.resize(2 * n, 6);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector2d model = q.head<2>() + q(3) * rot * c_.col(i);
      r.segment<2>(2 * i) = model - points.col(i);
      jacobian.block<2, 2>(2 * i, 0).setIdentity();
      jacobian.block<2, 1>(2 * i, 2) = q(3) * drot * c_.col(i);
      jacobian.block<2, 1>(2 * i, 3) = rot * c_.col(i);
      jacobian.block<2, 1>(2 * i, 4) = q(3) * rot * dc1_.col(i);
      jacobian.block<2, 1>(2 * i, 5) = q(3) * rot * dc2_.col(i);
    }
    return r.squaredNorm();
  }

  Eigen::VectorXd s_;
  double xi_ = std::numeric_limits<double>::quiet_NaN();
  SubstepBasis basis_;
  Eigen::Matrix2Xd c_, dc1_, dc2_;
  Eigen::VectorXd r_, trial_r_;
  Jacobian jacobian_, trial_jacobian_;
};

}  // namespace

Eigen::Vector2d fit_shape_to_points(const Eigen::Matrix2Xd& points, const Eigen::VectorXd& s,
                                    double xi, const Eigen::Vector2d& start, double* residual) {
  return PointFitter().fit(points, s, xi, start, residual);
}

Eigen::Matrix2Xd fit_frame_shapes(const std::vector<FramePoints>& frames, double xi,
                                  const std::function<void(std::size_t)>& on_frame) {
  const auto count = static_cast<int>(frames.size());
  std::vector<Eigen::Vector2d> chord_fits(frames.size());
#pragma omp parallel
  {
    ChordFitter chord_fitter;
#pragma omp for schedule(dynamic, 256)
    for (int i = 0; i < count; ++i) {
      chord_fits[static_cast<std::size_t>(i)] =
          chord_fitter.fit(frames[static_cast<std::size_t>(i)].chords, xi);
    }
  }
  Eigen::Matrix2Xd shapes(2, count);
#pragma omp parallel
  {
    PointFitter fitter;
#pragma omp for schedule(dynamic, 32)
    for (int i = 0; i < count; ++i) {
      const auto t = static_cast<std::size_t>(i);
      shapes.col(i) =
          fitter.fit(frames[t].points, frames[t].s, xi, window_median(chord_fits, 0, t));
      if (on_frame) on_frame(1);
    }
  }
  return shapes;
}

std::size_t xi_search_frame_fits(std::size_t frames, const WaveFitOptions& options) {
  const auto fits = [frames](std::size_t budget) {
    const std::size_t stride = std::max<std::size_t>(1, frames / std::max<std::size_t>(budget, 1));
    return (frames + stride - 1) / stride;
  };
  const auto coarse = static_cast<std::size_t>(
      std::floor((options.xi_max - options.xi_min) / options.xi_step + 1e-12) + 1);
  // The golden section shrinks 4 steps to 1e-4 by 0.618 per evaluation, plus its first two.
  const auto fine = static_cast<std::size_t>(
      std::ceil(std::log(1e-4 / (4 * options.xi_step)) / std::log((std::sqrt(5.0) - 1) / 2)) + 2);
  const auto budget = static_cast<std::size_t>(options.coarse_frames);
  return coarse * fits(budget) + fine * fits(3 * budget);
}

double fit_xi_to_points(const std::vector<FramePoints>& frames, const WaveFitOptions& options,
                        const std::function<void(std::size_t)>& on_frames) {
  UNDULATE_ASSERT(!frames.empty(), "no frames to fit");
  // The costs of the ξ values in `xis`, each the residual summed over every `stride`-th frame:
  // all (ξ, frame) fits in one parallel loop, each sum in frame order (the same result for any
  // thread count).
  const auto costs = [&frames, &on_frames](std::size_t frame_budget,
                                           const std::vector<double>& xis) {
    const std::size_t stride =
        std::max<std::size_t>(1, frames.size() / std::max<std::size_t>(frame_budget, 1));
    const std::size_t count = (frames.size() + stride - 1) / stride;
    std::vector<double> residuals(count * xis.size());
    const auto fits = static_cast<int>(residuals.size());
#pragma omp parallel
    {
      PointFitter fitter;
      ChordFitter chord_fitter;
#pragma omp for schedule(dynamic, 4)
      for (int job = 0; job < fits; ++job) {
        const auto j = static_cast<std::size_t>(job);
        const std::size_t t = (j % count) * stride;
        const double xi = xis[j / count];
        fitter.fit(frames[t].points, frames[t].s, xi, robust_start(frames, t, xi, chord_fitter),
                   &residuals[j]);
      }
    }
    std::vector<double> totals(xis.size(), 0.0);
    for (std::size_t x = 0; x < xis.size(); ++x) {
      for (std::size_t i = 0; i < count; ++i) totals[x] += residuals[x * count + i];
      if (on_frames) on_frames(count);
    }
    return totals;
  };
  const auto coarse_count = static_cast<std::size_t>(options.coarse_frames);
  return minimise_xi([&](const std::vector<double>& xis) { return costs(coarse_count, xis); },
                     [&](double xi) { return costs(3 * coarse_count, {xi})[0]; }, options);
}

double fit_xi_to_curvature(const Eigen::MatrixXd& kappa, const Eigen::VectorXd& s,
                           const WaveFitOptions& options) {
  const double total = kappa.squaredNorm();
  const auto cost = [&](double xi) {
    const Eigen::Matrix2Xd b = basis(s, xi);
    const Eigen::Matrix2d gram = b * b.transpose();
    const Eigen::MatrixX2d projections = basis_projections(kappa, b);
    return total - (projections.array() * (projections * gram.inverse()).array()).sum();
  };
  const auto grid = [&](const std::vector<double>& xis) {
    std::vector<double> costs;
    for (double xi : xis) costs.push_back(cost(xi));
    return costs;
  };
  return minimise_xi(grid, cost, options);
}

Eigen::Matrix2Xd project_curvature(const Eigen::MatrixXd& kappa, const Eigen::VectorXd& s,
                                   double xi) {
  const Eigen::Matrix2Xd b = basis(s, xi);
  return (b * b.transpose()).inverse() * basis_projections(kappa, b).transpose();
}

Eigen::MatrixXd reconstruct_curvature(const Eigen::Matrix2Xd& w, const Eigen::VectorXd& s,
                                      double xi) {
  return w.transpose().lazyProduct(basis(s, xi));
}

double r_squared(const Eigen::MatrixXd& kappa, const Eigen::MatrixXd& model,
                 const std::vector<bool>& rows) {
  double mean = 0.0;
  double count = 0.0;
  for (Eigen::Index t = 0; t < kappa.rows(); ++t) {
    if (!rows[static_cast<std::size_t>(t)]) continue;
    mean += kappa.row(t).sum();
    count += static_cast<double>(kappa.cols());
  }
  mean /= std::max(count, 1.0);
  double residual = 0.0, spread = 0.0;
  for (Eigen::Index t = 0; t < kappa.rows(); ++t) {
    if (!rows[static_cast<std::size_t>(t)]) continue;
    residual += (kappa.row(t) - model.row(t)).squaredNorm();
    spread += (kappa.row(t).array() - mean).square().sum();
  }
  return spread > 0 ? 1.0 - residual / spread : 0.0;
}

double pca_flatness(const Eigen::Matrix2d& covariance, Eigen::Vector2d* eigenvalues,
                    Eigen::Matrix2d* axes) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d v = eigen.eigenvalues().cwiseMax(0.0);  // ascending
  if (eigenvalues != nullptr) *eigenvalues = v;
  if (axes != nullptr) *axes = eigen.eigenvectors();
  return v(1) > 0 ? std::sqrt(v(0) / v(1)) : 0.0;
}

LoopShape analyse_loop(const Eigen::Matrix2Xd& w, const std::vector<bool>& usable,
                       const LoopOptions& options) {
  const auto n = static_cast<int>(w.cols());
  LoopShape out;
  int used = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int t = 0; t < n; ++t) {
    if (!usable[static_cast<std::size_t>(t)]) continue;
    mean += w.col(t);
    ++used;
  }
  if (used < 8)
    throw ComputationError("only " + std::to_string(used) +
                           " usable frames; at least 8 are needed");
  mean /= used;
  auto covariance = [&](const Eigen::Matrix2Xd& trajectory, const Eigen::Vector2d& centre) {
    Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
    for (int t = 0; t < n; ++t) {
      if (!usable[static_cast<std::size_t>(t)]) continue;
      const Eigen::Vector2d d = trajectory.col(t) - centre;
      c += d * d.transpose();
    }
    return Eigen::Matrix2d(c / std::max(used - 1, 1));
  };
  const Eigen::Matrix2d raw = covariance(w, mean);
  Eigen::Matrix2d axes;
  out.sigma_raw = pca_flatness(raw, nullptr, &axes);

  // Dominant frequency of the major-axis projection.
  const Eigen::VectorXd major = (w.colwise() - mean).transpose() * axes.col(1);
  out.frequency = dominant_frequency(major);

  // Measurement noise from second differences (white noise: var(Δ²w) = 6 σ²).
  Eigen::Matrix2d noise = Eigen::Matrix2d::Zero();
  int triples = 0;
  for (int t = 1; t + 1 < n; ++t) {
    if (!usable[static_cast<std::size_t>(t - 1)] || !usable[static_cast<std::size_t>(t)] ||
        !usable[static_cast<std::size_t>(t + 1)]) {
      continue;
    }
    const Eigen::Vector2d d = w.col(t + 1) - 2.0 * w.col(t) + w.col(t - 1);
    noise += d * d.transpose();
    ++triples;
  }
  if (triples > 0) noise /= 6.0 * triples;
  out.noise_covariance = noise;

  Eigen::Matrix2Xd smooth = w;
  double kept = 1.0;
  if (out.frequency > 0.0) {
    for (int k = 0; k < 2; ++k) {
      smooth.row(k) =
          lowpass(w.row(k).transpose(), options.lowpass_harmonics * out.frequency, &kept)
              .transpose();
    }
  }
  Eigen::Vector2d smooth_mean = Eigen::Vector2d::Zero();
  for (int t = 0; t < n; ++t) {
    if (usable[static_cast<std::size_t>(t)]) smooth_mean += smooth.col(t);
  }
  smooth_mean /= used;
  out.centre = smooth_mean;
  Eigen::Matrix2d corrected = covariance(smooth, smooth_mean);
  if (options.noise_correction) corrected -= kept * noise;
  Eigen::Vector2d values;
  out.sigma = pca_flatness(corrected, &values, nullptr);
  out.sigma_variance_ratio = values(1) > 0 ? values(0) / values(1) : 0.0;

  // Ellipse at the dominant frequency: w(t) ≈ c + a cos 2πft + b sin 2πft.
  Eigen::MatrixXd design(used, 3);
  Eigen::MatrixXd target(used, 2);
  for (int t = 0, row = 0; t < n; ++t) {
    if (!usable[static_cast<std::size_t>(t)]) continue;
    const double phase = kTwoPi * out.frequency * t;
    design.row(row) << 1.0, std::cos(phase), std::sin(phase);
    target.row(row) = w.col(t).transpose();
    ++row;
  }
  const Eigen::MatrixXd coefficients =
      (design.transpose() * design).ldlt().solve(design.transpose() * target);
  const Eigen::Matrix2d harmonic = coefficients.bottomRows(2).transpose();  // columns: cos, sin
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(harmonic, Eigen::ComputeFullU);
  out.ellipse_major = svd.singularValues()(0);
  out.ellipse_minor = svd.singularValues()(1);
  out.sigma_ellipse = out.ellipse_major > 0 ? out.ellipse_minor / out.ellipse_major : 0.0;
  double orientation =
      std::atan2(svd.matrixU()(1, 0), svd.matrixU()(0, 0)) * 180.0 / std::numbers::pi;
  if (orientation <= -90.0) orientation += 180.0;
  if (orientation > 90.0) orientation -= 180.0;
  out.ellipse_orientation_deg = orientation;
  out.ellipse_trajectory.resize(2, n);
  for (int t = 0; t < n; ++t) {
    const double phase = kTwoPi * out.frequency * t;
    out.ellipse_trajectory.col(t) = coefficients.row(0).transpose() +
                                    harmonic * Eigen::Vector2d(std::cos(phase), std::sin(phase));
  }
  // Direction from the harmonic's orientation: det > 0 runs counter-clockwise.
  out.head_to_tail = harmonic.determinant() < 0.0;
  return out;
}

}  // namespace undulate::kinematics
