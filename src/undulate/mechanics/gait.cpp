#include "undulate/mechanics/gait.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}

FourierGait::FourierGait(Eigen::VectorXd offset, Eigen::MatrixXd cosine, Eigen::MatrixXd sine,
                         std::string description)
    : offset_(std::move(offset)),
      cosine_(std::move(cosine)),
      sine_(std::move(sine)),
      description_(std::move(description)) {
  if (cosine_.rows() != offset_.size() || sine_.rows() != offset_.size() ||
      cosine_.cols() != sine_.cols()) {
    throw std::invalid_argument(
        "Fourier gait: the coefficients' shapes disagree: offset (" +
        std::to_string(offset_.size()) + "), cosine (" + std::to_string(cosine_.rows()) + ", " +
        std::to_string(cosine_.cols()) + "), sine (" + std::to_string(sine_.rows()) + ", " +
        std::to_string(sine_.cols()) + "); expected (m), (m, K), (m, K)");
  }
}

FourierGait FourierGait::reversed() const {
  return FourierGait(offset_, cosine_, -sine_, description_);
}

Eigen::VectorXd FourierGait::shape(double phi) const {
  Eigen::VectorXd r = offset_;
  for (int k = 1; k <= harmonics(); ++k) {
    r += cosine_.col(k - 1) * std::cos(k * phi) + sine_.col(k - 1) * std::sin(k * phi);
  }
  return r;
}

Eigen::VectorXd FourierGait::velocity(double phi) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(offset_.size());
  for (int k = 1; k <= harmonics(); ++k) {
    v += k * (sine_.col(k - 1) * std::cos(k * phi) - cosine_.col(k - 1) * std::sin(k * phi));
  }
  return v;
}

double FourierGait::signed_area() const {
  if (shape_dim() != 2) {
    throw std::invalid_argument("the signed area needs a 2-D loop, the gait has " +
                                std::to_string(shape_dim()) + " shape coordinates");
  }
  // ½∮ r₁ dr₂ − r₂ dr₁ = π Σ_k k (a_k,1 b_k,2 − b_k,1 a_k,2).
  double area = 0.0;
  for (int k = 1; k <= harmonics(); ++k) {
    area += k * (cosine_(0, k - 1) * sine_(1, k - 1) - sine_(0, k - 1) * cosine_(1, k - 1));
  }
  return std::numbers::pi * area;
}

FourierGait ellipse_gait(const Eigen::Vector2d& centre, double amplitude, double flatness,
                         double angle_deg, bool clockwise, const std::string& description) {
  const double c = std::cos(angle_deg * kDegree);
  const double s = std::sin(angle_deg * kDegree);
  const Eigen::Vector2d major(c * amplitude, s * amplitude);
  const Eigen::Vector2d minor =
      (clockwise ? -1.0 : 1.0) * flatness * amplitude * Eigen::Vector2d(-s, c);
  return FourierGait(centre, major, minor, description);
}

FourierGait sinusoid_gait(double amplitude, double phase_lag_deg, const std::string& description) {
  const double psi = phase_lag_deg * kDegree;
  // A sin(φ + ψ) = A sin ψ cos φ + A cos ψ sin φ.
  const Eigen::Vector2d cosine(0.0, amplitude * std::sin(psi));
  const Eigen::Vector2d sine(amplitude, amplitude * std::cos(psi));
  return FourierGait(Eigen::Vector2d::Zero(), cosine, sine, description);
}

namespace {

// Least-squares Fourier series through samples at the given (increasing) phases.
FourierGait fit_series(const Eigen::MatrixXd& samples, const std::vector<double>& phase,
                       int harmonics, const std::string& description) {
  const int m = static_cast<int>(samples.rows());
  const int count = static_cast<int>(samples.cols());
  Eigen::MatrixXd design(count, 1 + 2 * harmonics);
  for (int t = 0; t < count; ++t) {
    design(t, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      design(t, 2 * k - 1) = std::cos(k * phase[static_cast<std::size_t>(t)]);
      design(t, 2 * k) = std::sin(k * phase[static_cast<std::size_t>(t)]);
    }
  }
  const Eigen::MatrixXd coefficients = design.colPivHouseholderQr().solve(samples.transpose());
  Eigen::MatrixXd cosine(m, harmonics);
  Eigen::MatrixXd sine(m, harmonics);
  for (int k = 1; k <= harmonics; ++k) {
    cosine.col(k - 1) = coefficients.row(2 * k - 1).transpose();
    sine.col(k - 1) = coefficients.row(2 * k).transpose();
  }
  return FourierGait(coefficients.row(0).transpose(), cosine, sine, description);
}

// Unwraps angles into a continuous sequence.
std::vector<double> unwrap(const std::vector<double>& angles) {
  std::vector<double> out(angles.size());
  for (std::size_t t = 0; t < angles.size(); ++t) {
    out[t] = t == 0
                 ? angles[0]
                 : out[t - 1] + std::remainder(angles[t] - angles[t - 1], 2.0 * std::numbers::pi);
  }
  return out;
}

}  // namespace

FourierGait fit_measured_loop(const Eigen::MatrixXd& samples, int harmonics,
                              const std::string& description) {
  const int count = static_cast<int>(samples.cols());
  if (samples.rows() != 2)
    throw InputError(description + ": a measured loop needs 2 shape coordinates");
  if (count < 2 * harmonics + 2) {
    throw InputError(description + ": " + std::to_string(count) + " frames are too few to fit " +
                     std::to_string(harmonics) + " harmonics");
  }
  for (int k = 0; k < count; ++k) {
    if (!samples.col(k).allFinite()) {
      throw InputError(description + ": shape " + std::to_string(k) + " of the loop is not finite");
    }
  }
  // First phase estimate: the angle about the centre after scaling the principal axes to unit
  // variance (a rotation, never a reflection, so the direction is kept).
  const Eigen::Vector2d centre = samples.rowwise().mean();
  const Eigen::MatrixXd centred = samples.colwise() - centre;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(centred * centred.transpose() / count);
  Eigen::Matrix2d axes = eigen.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);
  const Eigen::Vector2d spread = eigen.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
  const Eigen::Matrix2d whiten = spread.cwiseInverse().asDiagonal() * axes.transpose();
  std::vector<double> angles(static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t) {
    const Eigen::Vector2d w = whiten * centred.col(t);
    angles[static_cast<std::size_t>(t)] = std::atan2(w.y(), w.x());
  }
  std::vector<double> phase = unwrap(angles);
  const double winding = (phase.back() - phase.front()) / (2.0 * std::numbers::pi);
  if (std::abs(winding) < 1.0) {
    throw InputError(description + ": the shape trajectory winds " +
                     format_number(std::abs(winding)) +
                     " times around its centre; at least one full cycle is needed");
  }
  FourierGait fit = fit_series(samples, phase, harmonics, description);
  // Refine: each frame's phase is that of the nearest point of the fitted loop, then refit.
  constexpr int kSearch = 720;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Eigen::Vector2d> curve(kSearch);
    for (int i = 0; i < kSearch; ++i)
      curve[static_cast<std::size_t>(i)] = fit.shape(2.0 * std::numbers::pi * i / kSearch);
    for (int t = 0; t < count; ++t) {
      int best = 0;
      double best_distance = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kSearch; ++i) {
        const double d = (curve[static_cast<std::size_t>(i)] - samples.col(t)).squaredNorm();
        if (d < best_distance) {
          best_distance = d;
          best = i;
        }
      }
      angles[static_cast<std::size_t>(t)] = 2.0 * std::numbers::pi * best / kSearch;
    }
    phase = unwrap(angles);
    fit = fit_series(samples, phase, harmonics, description);
  }
  if (phase.back() > phase.front()) return fit;
  // The data ran toward decreasing φ: reverse the parametrisation to keep its direction.
  return fit.reversed();
}

}  // namespace undulate::mechanics
