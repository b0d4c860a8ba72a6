#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace undulate::io {

/// Tracked 2-D points of one animal (science.md §6): frames × points, in the tracker's units and
/// orientation (video y down). Missing values are NaN; `likelihood` is 1 where a format has none.
struct TrackSet {
  std::string source;
  /// "deeplabcut-csv", "deeplabcut-h5", "sleap-csv", "sleap-h5" or "long-csv".
  std::string format;
  std::vector<std::string> point_names;
  /// The frame number the tracker gave each row.
  std::vector<long> frames;
  Eigen::MatrixXd x;
  Eigen::MatrixXd y;
  Eigen::MatrixXd likelihood;

  int frame_count() const { return static_cast<int>(x.rows()); }
  int point_count() const { return static_cast<int>(x.cols()); }
  /// Column of a named point; InputError listing the names when absent.
  int point(const std::string& name) const;
};

/// Column names of a plain long CSV (one row per frame and point).
struct LongCsvColumns {
  std::string frame = "frame";
  std::string point = "point";
  std::string x = "x";
  std::string y = "y";
  /// Optional; empty or absent means likelihood 1.
  std::string likelihood = "likelihood";
};

struct TrackReadOptions {
  /// Multi-animal files: the individual (DeepLabCut) or track (SLEAP) to read; empty = the first.
  std::string individual;
  /// 3-D DeepLabCut files: the two coordinates analysed, "xy", "xz" or "yz".
  std::string plane = "xy";
  LongCsvColumns columns;
};

/// Reads DeepLabCut CSV (single-animal, multi-animal, 3-D) and fixed-format .h5, SLEAP analysis
/// HDF5 and CSV, and plain long CSV, detected from the content. Every malformed input is an
/// InputError naming the file, the line or dataset, and the field.
TrackSet read_tracks(const std::string& path, const TrackReadOptions& options = {});

/// Writes a TrackSet as a single-animal DeepLabCut CSV (scorer "undulate"), atomically.
void write_deeplabcut_csv(const std::string& path, const TrackSet& tracks);

/// A curvature matrix for users whose tracker already gives κ(s, t): one row per frame, one
/// column per arc-length sample, uniform in s ∈ [0, 1] (BL⁻¹). An optional header row is skipped.
Eigen::MatrixXd read_curvature_matrix(const std::string& path);

/// True when every cell of the first data line is a number (a curvature matrix, not tracks).
bool looks_like_curvature_matrix(const std::string& path);

}  // namespace undulate::io
