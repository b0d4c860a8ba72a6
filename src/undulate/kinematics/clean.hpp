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

/// Tracking glitches (a point that jumps away for a frame or two, with high likelihood):
/// a point farther than `distance` (input units) from the median of its own positions over the
/// `window` frames centred on it (x and y medians apart, over the frames where it is valid, at
/// least 3) is treated as missing. Steady motion keeps a point at its running median whatever its
/// speed, so jumps are caught and motion is not, as long as a point moves well under distance/2 a
/// frame (next to a glitch of g frames the median shifts by up to g frames' motion); a window of w
/// frames catches runs of up to (w − 1)/2 glitched frames. window = 0: no rejection
/// (docs/kinematics.md, cleaning).
struct OutlierRejection {
  int window = 0;
  double distance = 0.0;
};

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
