#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/analysis.hpp"
#include "undulate/kinematics/phase.hpp"
#include "undulate/kinematics/trial.hpp"

namespace undulate::kinematics {

/// Hildebrand's symmetrical-gait class from the limb phase (hind → same-side fore footfall, as a
/// fraction of the stride): eight bands of 1/8 centred on 0 (pace), 1/8 (lateral-sequence lateral
/// couplets), 1/4 (lateral-sequence singlefoot), 3/8 (lateral-sequence diagonal couplets), 1/2
/// (trot), 5/8, 3/4, 7/8 (the diagonal-sequence counterparts).
std::string hildebrand_class(double limb_phase);

/// One foot's stance, strides and coordination with its girdle.
struct LimbCoordination {
  std::string name;
  bool present = false;
  std::vector<bool> stance;
  std::vector<int> footfalls;
  std::vector<double> stride_duty_factors;
  double duty_factor = 0.0;
  /// Fore–aft excursion of the foot relative to its girdle (BL, + toward the head).
  Eigen::VectorXd excursion;
  /// Phase of the excursion minus the phase of the girdle's convexity toward this foot's side,
  /// sampled at each footfall.
  CircularSummary body_phase;
  /// "in phase", "anti-phase", "shifted" or "not phase-locked" (Rayleigh p ≥ 0.05).
  std::string verdict;
};

struct StrideRecord {
  int start_frame = 0;
  int end_frame = 0;
  double duration_s = 0.0;
  /// Centre-of-mass advance over the stride, BL.
  double length_bl = 0.0;
  std::array<double, 4> duty_factors{};
  double limb_phase_left = 0.0;
  double limb_phase_right = 0.0;
  std::string sequence;
  /// Flatness and amplitude of the (w₁, w₂) loop within the stride.
  double sigma = 0.0;
  double amplitude = 0.0;
};

struct Coordination {
  /// FL, FR, HL, HR.
  std::array<LimbCoordination, 4> limbs;
  double stance_speed = 0.0;
  Eigen::VectorXd fore_girdle_phase;
  Eigen::VectorXd hind_girdle_phase;
  Eigen::VectorXd w1_phase;
  Eigen::VectorXd w2_phase;
  /// Circular mean over strides and both sides, as a fraction of a stride, and its circular s.d.
  double limb_phase = 0.0;
  double limb_phase_sd = 0.0;
  double duty_factor = 0.0;
  std::string sequence;
  std::string hildebrand;
  std::vector<StrideRecord> strides;
};

/// Footfalls, duty factors, limb phase, Hildebrand class and limb–body phases for the feet named
/// in the trial config. Girdles: the fore feet's is the s = 0 landmark, the hind feet's s = 1.
/// InputError when a configured foot is not in the file.
Coordination analyze_coordination(const io::TrackSet& tracks, const TrialConfig& config,
                                  const TrialAnalysis& wave, const CoordinationOptions& options);

nlohmann::json coordination_summary(const Coordination& coordination);

}  // namespace undulate::kinematics
