#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "undulate/kinematics/curvature.hpp"

namespace undulate::kinematics {

/// Tangent angles of one frame's chords (unwrapped along the body), each the mean tangent angle
/// over its arc interval [s_start, s_end].
struct ChordAngles {
  Eigen::VectorXd s_start;
  Eigen::VectorXd s_end;
  Eigen::VectorXd angle;
};
ChordAngles chord_angles(const Midline& midline);

/// Range and resolution of the spatial-frequency search (waves per BL).
struct WaveFitOptions {
  double xi_min = 0.2;
  double xi_max = 2.5;
  double xi_step = 0.1;
  /// Frames (evenly spread) used by the coarse grid search of the position fit.
  int coarse_frames = 60;
};

/// Shape (w₁, w₂) of one frame by least squares on its chord angles,
/// θ̄_c = θ₀ + w₁ B̄₁(c) + w₂ B̄₂(c), B_j = ∫₀ˢ b_j, bars the means over each chord.
/// `residual` receives the sum of squared residuals.
Eigen::Vector2d fit_shape_to_chords(const ChordAngles& chords, double xi,
                                    double* residual = nullptr);

/// Maximum-likelihood fit of one frame's marker positions (2 × n, at arc positions s ∈ [0, 1])
/// to the curvature-basis body P(s) = p₀ + L R(θ₀) c(s), c(s) = −∫₀ˢ(cos φ, sin φ),
/// φ = w₁B₁ + w₂B₂, by damped Gauss–Newton from `start` (e.g. the chord fit). Unknowns p₀, θ₀, L,
/// w; returns w, and the sum of squared position residuals in `residual` (units²).
Eigen::Vector2d fit_shape_to_points(const Eigen::Matrix2Xd& points, const Eigen::VectorXd& s,
                                    double xi, const Eigen::Vector2d& start,
                                    double* residual = nullptr);

/// One frame's markers for the position fit, with its chord angles (the fit's starting point).
struct FramePoints {
  Eigen::Matrix2Xd points;
  Eigen::VectorXd s;
  ChordAngles chords;
};

/// The position fit of every frame (2 × frames), each started from the robust start: the
/// componentwise median of the chord fits at ξ over frames t − 3 … t + 3 (robust to the
/// heavy-tailed chord-angle noise of single frames), each frame's chord fit done once rather than
/// once per window holding it; `on_frame`, when given, is told of each fit (from several threads).
Eigen::Matrix2Xd fit_frame_shapes(const std::vector<FramePoints>& frames, double xi,
                                  const std::function<void(std::size_t)>& on_frame = {});

/// ξ minimising the total position residual of the fits from the robust start: a grid search on at
/// most `options.coarse_frames` evenly spread frames, then golden-section refinement on up to 3× as
/// many. Robust where chord angles are too noisy (≥ 2 % of BL at 21 points).
/// `on_frames`, when given, is told how many frame fits each cost evaluation did (for progress).
double fit_xi_to_points(const std::vector<FramePoints>& frames, const WaveFitOptions& options,
                        const std::function<void(std::size_t)>& on_frames = {});

/// Cost evaluations of the ξ search and the frames each fits, for a progress total.
std::size_t xi_search_frame_fits(std::size_t frames, const WaveFitOptions& options);

/// ξ by the literal criterion ‖κ − Bᵀ(BBᵀ)⁻¹Bκ‖ on a curvature matrix (frames × samples at `s`).
double fit_xi_to_curvature(const Eigen::MatrixXd& kappa, const Eigen::VectorXd& s,
                           const WaveFitOptions& options);

/// (w₁, w₂) per frame (2 × frames) by projecting κ onto B = [sin 2πξs; cos 2πξs].
Eigen::Matrix2Xd project_curvature(const Eigen::MatrixXd& kappa, const Eigen::VectorXd& s,
                                   double xi);

/// κ reconstructed from w (frames × samples).
Eigen::MatrixXd reconstruct_curvature(const Eigen::Matrix2Xd& w, const Eigen::VectorXd& s,
                                      double xi);

/// 1 − SS_res/SS_tot of a reconstruction against κ, over the rows flagged in `rows`.
double r_squared(const Eigen::MatrixXd& kappa, const Eigen::MatrixXd& model,
                 const std::vector<bool>& rows);

/// The (w₁, w₂) trajectory's shape: flatness, ellipse, direction, frequency (science.md §6).
struct LoopShape {
  /// √(λ₂/λ₁) of the noise-corrected PCA of the low-passed trajectory.
  double sigma = 0.0;
  /// λ₂/λ₁ — the paper's literal "share of variance" ratio (= sigma²).
  double sigma_variance_ratio = 0.0;
  /// √(λ₂/λ₁) of the raw trajectory, without filtering or noise correction.
  double sigma_raw = 0.0;
  /// Minor/major axis of the ellipse fitted at the dominant frequency.
  double sigma_ellipse = 0.0;
  /// Direction of the ellipse's major axis, degrees from the w₁ axis, in (−90, 90].
  double ellipse_orientation_deg = 0.0;
  double ellipse_major = 0.0;
  double ellipse_minor = 0.0;
  /// Clockwise loops in (w₁, w₂) are head-to-tail travelling waves.
  bool head_to_tail = true;
  /// Cycles per frame.
  double frequency = 0.0;
  Eigen::Matrix2d noise_covariance = Eigen::Matrix2d::Zero();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  /// The fitted ellipse evaluated at every frame (2 × frames).
  Eigen::Matrix2Xd ellipse_trajectory;
};

/// √(λ₂/λ₁) of a 2×2 covariance (0 when λ₁ = 0); optionally its eigenvalues (ascending, clamped
/// at 0) and eigenvectors.
double pca_flatness(const Eigen::Matrix2d& covariance, Eigen::Vector2d* eigenvalues = nullptr,
                    Eigen::Matrix2d* axes = nullptr);

struct LoopOptions {
  /// Low-pass cutoff in multiples of the dominant frequency.
  double lowpass_harmonics = 3.0;
  /// Subtract the measurement-noise covariance (from second differences in time) before PCA.
  bool noise_correction = true;
};

/// Analyses a uniformly sampled trajectory (2 × frames); frames with usable[t] false were filled by
/// interpolation and are left out of every statistic.
LoopShape analyse_loop(const Eigen::Matrix2Xd& w, const std::vector<bool>& usable,
                       const LoopOptions& options);

}  // namespace undulate::kinematics
