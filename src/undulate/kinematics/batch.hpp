#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "undulate/io/task_runner.hpp"
#include "undulate/kinematics/report.hpp"
#include "undulate/stats/hypothesis.hpp"

namespace undulate::kinematics {

/// One manifest row: a trial's tracks, optional config and frame rate, and its grouping values.
struct ManifestTrial {
  int line = 0;
  std::string path;
  std::string config;
  std::optional<double> fps;
  /// Values of the free grouping columns (species, substrate, individual, …), in column order.
  std::vector<std::string> groups;
};

/// A batch manifest (CSV): a `path` column (required), optional `config` and `fps` columns, and
/// any other columns as grouping columns. Relative paths are taken from the manifest's folder.
struct Manifest {
  std::string path;
  std::vector<std::string> group_columns;
  std::vector<ManifestTrial> trials;
};

/// InputError naming the line and column for a bad manifest.
Manifest read_manifest(const std::string& path);

/// A trial's outcome: its metrics, or the error that stopped it.
struct BatchRow {
  ManifestTrial trial;
  bool ok = false;
  std::string error;
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<std::pair<std::string, std::string>> labels;
};

/// Runs every trial on `tasks` (by default over this process's cores); a failing trial is reported
/// in its row and does not stop the batch. `overrides` ("key.path=value") are applied to every
/// trial's config. `on_trial` is called once per finished trial, one call at a time. The rows come
/// back in manifest order, the same wherever the trials ran; where `tasks` does not collect (an
/// MPI job's other ranks) there are none.
std::vector<BatchRow> run_batch(const Manifest& manifest, const std::vector<std::string>& overrides,
                                const std::function<void()>& on_trial = {},
                                const io::TaskRunner& tasks = io::local_tasks());

/// Names of the metrics a row carries (the same for every trial).
std::vector<std::string> metric_names();

/// mean, s.d., n of a metric within each value of a grouping column.
struct GroupSummary {
  std::string column;
  std::string group;
  std::string metric;
  stats::Summary summary;
};
std::vector<GroupSummary> group_summaries(const Manifest& manifest,
                                          const std::vector<BatchRow>& rows);

/// Student and Welch t-tests of `metric` between every pair of groups of `column`.
struct GroupComparison {
  std::string metric;
  std::string column;
  std::string group_a;
  std::string group_b;
  stats::Summary a;
  stats::Summary b;
  stats::TestResult student;
  stats::TestResult welch;
};
std::vector<GroupComparison> compare_groups(const Manifest& manifest,
                                            const std::vector<BatchRow>& rows,
                                            const std::string& metric, const std::string& column);

/// Pearson's ρ between two metrics, or a metric and a numeric grouping column.
stats::Correlation correlate(const Manifest& manifest, const std::vector<BatchRow>& rows,
                             const std::string& first, const std::string& second);

}  // namespace undulate::kinematics
