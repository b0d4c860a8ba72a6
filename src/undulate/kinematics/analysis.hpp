#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/trial.hpp"
#include "undulate/kinematics/wave.hpp"

namespace undulate::kinematics {

/// Everything `undulate analyze` reports for one trial (science.md §6).
struct TrialAnalysis {
  std::string source;
  std::string format;
  std::vector<std::string> midline_points;
  int frames_total = 0;
  int frames_used = 0;
  long points_dropped = 0;
  /// Outliers in time (tracks.outlier_window, outlier_distance), dropped before gaps are filled.
  long points_rejected = 0;
  long points_filled = 0;
  double fps = 0.0;
  /// Spatial frequency (waves per BL) from the tangent-angle fit, and by the literal curvature
  /// projection criterion.
  double xi = 0.0;
  double xi_curvature = 0.0;
  double wavelength = 0.0;
  LoopShape loop;
  double frequency_hz = 0.0;
  /// R² of κ against its projection on the two modes (the share of variance they capture), and
  /// against κ rebuilt from the fitted ellipse.
  double r2_projection = 0.0;
  double r2_ellipse = 0.0;
  /// Median body length (input units) and forward speed; NaN (null in JSON) where the input has
  /// no positions (a curvature matrix) or the trial no measurable duration or frequency.
  double body_length = std::numeric_limits<double>::quiet_NaN();
  double speed_bl_per_s = std::numeric_limits<double>::quiet_NaN();
  double speed_bl_per_cycle = std::numeric_limits<double>::quiet_NaN();
  std::vector<long> frames;
  Eigen::VectorXd time;
  std::vector<bool> usable;
  /// (w₁, w₂) per frame (2 × frames), interpolated across unusable frames.
  Eigen::Matrix2Xd shape;
  Eigen::VectorXd s_grid;
  /// κ(s, t), frames × samples, BL⁻¹ (NaN rows for unusable frames).
  Eigen::MatrixXd curvature;
  Eigen::MatrixXd curvature_projection;
  Eigen::MatrixXd curvature_ellipse;
  /// Centre of mass per frame (input units, world frame y up).
  Eigen::Matrix2Xd centre_of_mass;
  /// Lateral-excursion frequency of the last midline marker (Hz), a check on frequency_hz; NaN
  /// where the input has no positions.
  double tail_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  /// Longest run of contiguous usable frames.
  int longest_usable_run = 0;
  std::vector<std::string> warnings;
  /// "good" (no quality warning), "questionable" (one) or "unreliable" (two or more).
  std::string quality = "good";
};

/// Progress of the fit over frames: `start(total frame fits)` once, then `advance(n)` as they
/// are done (from several threads). Either may be empty.
struct FitProgress {
  std::function<void(std::size_t)> start;
  std::function<void(std::size_t)> advance;
};

/// The whole pipeline on tracked points: select and order the midline, cut-off and gap filling,
/// per-frame midline and κ, ξ and (w₁, w₂), flatness, direction, frequency, body length and speed.
/// InputError for an unknown body part, a zero frame rate or too few usable frames.
/// ComputationError naming the value when a result is not finite (e.g. inputs that overflow).
TrialAnalysis analyze_tracks(const io::TrackSet& tracks, const TrialConfig& config,
                             const FitProgress& progress = {});

/// The wave part of the pipeline on a curvature matrix (frames × uniform s samples, BL⁻¹).
TrialAnalysis analyze_curvature(const Eigen::MatrixXd& kappa, const TrialConfig& config,
                                const std::string& source);

/// summary.json body: every scalar with its unit.
nlohmann::json analysis_summary(const TrialAnalysis& analysis);

}  // namespace undulate::kinematics
