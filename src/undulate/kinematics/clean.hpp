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
  long points_dropped = 0;  // under the cut-off or missing in the file
  long points_filled = 0;   // restored by interpolation
};

/// Drops points with likelihood < pcutoff (and NaN ones), fills runs of up to `max_gap` missing
/// frames per point by linear interpolation between valid neighbours (never extrapolating), and
/// flips y when `y_down`. `columns` picks and orders the points (head → tail).
CleanTracks clean_tracks(const io::TrackSet& tracks, const std::vector<int>& columns,
                         double pcutoff, int max_gap, bool y_down);

}  // namespace undulate::kinematics
