#pragma once

#include <map>
#include <string>
#include <vector>

#include "undulate/io/config.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/clean.hpp"
#include "undulate/kinematics/curvature.hpp"
#include "undulate/kinematics/wave.hpp"

namespace undulate::kinematics {

/// Limb landmarks (fore/hind, left/right); empty when not tracked.
struct Feet {
  std::string fore_left, fore_right, hind_left, hind_right;
  bool any() const {
    return !fore_left.empty() || !fore_right.empty() || !hind_left.empty() || !hind_right.empty();
  }
};

/// Settings of the footfall and phase analysis (docs/coordination.md).
struct CoordinationOptions {
  /// A foot is in stance while its speed is below this (BL/s); 0 = 0.3 × the body's forward speed.
  double stance_speed = 0.0;
  /// It leaves stance only above stance_speed × hysteresis.
  double hysteresis = 1.5;
  /// Stance or swing runs shorter than this many frames are merged into their neighbours;
  /// 0 = a tenth of the body-wave cycle.
  int min_phase_frames = 0;
  /// Foot positions are smoothed over this many frames (centred moving average) before speeds;
  /// 0 = a tenth of the body-wave cycle (odd, at least 3).
  int speed_window = 0;
};

/// How to read and analyse one tracked trial (science.md §6; schema in docs/kinematics.md).
struct TrialConfig {
  /// Midline body parts head → tail; empty = every part in file order.
  std::vector<std::string> midline;
  /// Landmarks of s = 0 and s = 1; empty = first / last midline part.
  std::string s0, s1;
  Feet feet;
  /// Points with likelihood below this are dropped (DeepLabCut's default p-cutoff).
  double pcutoff = 0.6;
  /// Frame rate in Hz (> 0); 0 means "not given", an error when time is needed.
  double fps = 0.0;
  std::string units = "px";
  /// Physical units per input unit (e.g. mm per px), for reporting lengths.
  double scale = 1.0;
  /// Video trackers put y down; undulate flips it so the world frame has y up (science.md §1).
  bool y_down = true;
  /// Gaps up to this many frames are filled by linear interpolation in time.
  int max_gap = 5;
  /// Tracking glitches: a point farther than `outlier_distance` (BL) from the median of its
  /// positions over its `outlier_window` nearest valid frames is dropped before gaps are filled
  /// (kinematics::OutlierRejection, outlier_rejection); window 0 = none.
  int outlier_window = 5;
  double outlier_distance = 0.2;  // at most kMaxOutlierDistance
  /// Arc-length samples of κ(s, t) written to curvature.csv.
  int samples = 41;
  CurvatureOptions curvature;
  WaveFitOptions wave;
  LoopOptions loop;
  CoordinationOptions coordination;
  io::TrackReadOptions reading;
  /// Where each name-valued setting came from ("trial.toml:3: body.midline", "override ..."), keyed
  /// by key path, so a name the data lack is blamed on the setting, not on the data file.
  std::map<std::string, std::string> origin;
};

/// Checks that every body part named by the config (midline, s0, s1, feet) is in the tracks;
/// InputError naming the config key, the data file and the parts it has.
void check_track_names(const io::TrackSet& tracks, const TrialConfig& config);

/// The largest |coordinate| analysed (any unit): with it squared distances and their sums over a
/// trial stay far from overflowing a double, so that results do not depend on the unit.
constexpr double kMaxCoordinate = 1e100;

/// The largest tracks.outlier_distance (BL): farther than that, nothing is an outlier.
constexpr double kMaxOutlierDistance = 10.0;

/// The config's outlier rejection for a body `body_length` long (input units): its window, and
/// its distance in input units; none where the window is 0, the length is not positive (or NaN:
/// no frame to measure it) or the distance overflows.
OutlierRejection outlier_rejection(const TrialConfig& config, double body_length);

/// Checks the coordinates of the body parts `columns` that the analysis would use (finite, and
/// likelihood ≥ `pcutoff`; the others are missing points) against ±kMaxCoordinate; InputError
/// naming the file, the first such frame, the body part and the coordinate.
void check_track_coordinates(const io::TrackSet& tracks, const std::vector<int>& columns,
                             double pcutoff);

/// Upper bound of analysis.xi_max (waves per body length): bounds the ξ search's work.
constexpr double kMaxXi = 20.0;

/// The trial TOML at `path` (an empty path gives the defaults) with the overrides applied.
io::ConfigDocument open_trial_document(const std::string& path,
                                       const std::vector<std::string>& overrides);

/// Reads a trial config; InputError with the key path and line for bad values or unknown keys.
TrialConfig read_trial_config(io::ConfigDocument& document);

}  // namespace undulate::kinematics
