#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "undulate/io/tracks.hpp"

namespace undulate::kinematics {

/// Selected points of a trial after the likelihood cut-off and gap filling, world frame (y up).
struct CleanTracks {
  Eigen::MatrixXd x;  // frames × points, NaN where still missing
  Eigen::MatrixXd y;
  /// A frame is usable when both landmarks (first and last column) and at least 4 points are
  /// present.
  std::vector<bool> usable;
  int frames_used = 0;
  long points_dropped = 0;   // under the cut-off or missing in the file
  long points_rejected = 0;  // outliers in time (OutlierRejection), dropped before filling
  long points_filled = 0;    // restored by interpolation
};

/// The widest outlier window (frames).
constexpr int kMaxOutlierWindow = 25;

/// Tracking glitches (a point that jumps away for a frame or two, with high likelihood):
/// a point farther than `distance` (input units) from the median of its own positions (x and y
/// apart) over its `window` valid frames nearest in time (centred on it where it can be; shifted
/// at the trial's ends and beside gaps; all within window − 1 frames; at least 3) is treated as
/// missing. A window of w catches runs of up to (w − 1)/2 glitched frames anywhere. Steady motion
/// is not caught as long as a point moves less than distance / ((w − 1)/2) a frame: the median is
/// up to (w − 1)/2 frames' motion away where the window is shifted or beside a glitch.
/// window = 0: no rejection (docs/kinematics.md, cleaning).
struct OutlierRejection {
  int window = 0;
  double distance = 0.0;
};

/// Whether `window` is an OutlierRejection window: 0, or odd in [3, kMaxOutlierWindow].
constexpr bool valid_outlier_window(int window) {
  return window == 0 || (window >= 3 && window % 2 == 1 && window <= kMaxOutlierWindow);
}

/// Median over frames of the polyline through `columns` (input units), over the frames where
/// every one of them is finite with likelihood ≥ pcutoff; NaN when there is no such frame.
double median_polyline_length(const io::TrackSet& tracks, const std::vector<int>& columns,
                              double pcutoff);

/// Drops points with likelihood < pcutoff (and NaN ones), then the outliers `outliers` names,
/// fills runs of up to `max_gap` missing frames per point by linear interpolation between valid
/// neighbours (never extrapolating), and flips y when `y_down`. `columns` picks and orders the
/// points (head → tail). std::invalid_argument for an even or negative window or a window without
/// a positive finite distance.
CleanTracks clean_tracks(const io::TrackSet& tracks, const std::vector<int>& columns,
                         double pcutoff, int max_gap, bool y_down,
                         const OutlierRejection& outliers = {});

}  // namespace undulate::kinematics
