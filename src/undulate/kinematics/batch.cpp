#include "undulate/kinematics/batch.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "undulate/core/error.hpp"
#include "undulate/io/bytes.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/io/results.hpp"

namespace undulate::kinematics {
namespace {

TrialReport run_one(const ManifestTrial& trial, const std::vector<std::string>& overrides) {
  io::ConfigDocument document = open_trial_document(trial.config, overrides);
  if (trial.fps) document.set("tracks.fps=" + io::format_double(*trial.fps));
  return run_trial(trial.path, read_trial_config(document));
}

// Values of a metric, or of a numeric grouping column, per successful row (NaN otherwise).
std::vector<double> column_values(const Manifest& manifest, const std::vector<BatchRow>& rows,
                                  const std::string& name) {
  const auto names = metric_names();
  const auto metric = std::find(names.begin(), names.end(), name);
  const auto group = std::find(manifest.group_columns.begin(), manifest.group_columns.end(), name);
  if (metric == names.end() && group == manifest.group_columns.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError("no metric or manifest column '" + name + "' (metrics: " + known + ")");
  }
  std::vector<double> values;
  for (const auto& row : rows) {
    double v = std::numeric_limits<double>::quiet_NaN();
    if (row.ok && metric != names.end()) {
      v = row.metrics[static_cast<std::size_t>(metric - names.begin())].second;
    } else if (row.ok) {
      double parsed = 0.0;
      if (io::parse_double(
              row.trial.groups[static_cast<std::size_t>(group - manifest.group_columns.begin())],
              parsed)) {
        v = parsed;
      }
    }
    values.push_back(v);
  }
  return values;
}

std::size_t group_index(const Manifest& manifest, const std::string& column) {
  const auto it = std::find(manifest.group_columns.begin(), manifest.group_columns.end(), column);
  if (it == manifest.group_columns.end()) {
    throw InputError(manifest.path + ": no grouping column '" + column + "'");
  }
  return static_cast<std::size_t>(it - manifest.group_columns.begin());
}

}  // namespace

Manifest read_manifest(const std::string& path) {
  const io::CsvDocument csv = io::read_csv(path);
  Manifest m;
  m.path = path;
  const std::size_t path_column = csv.column("path");
  std::optional<std::size_t> config_column, fps_column;
  std::vector<std::size_t> group_columns;
  for (std::size_t c = 0; c < csv.header.size(); ++c) {
    const std::string& name = csv.header[c];
    if (name.empty()) {
      throw InputError(path + ":" + std::to_string(csv.header_line) + ": column " +
                       std::to_string(c + 1) + ": empty column name");
    }
    if (name == "config")
      config_column = c;
    else if (name == "fps")
      fps_column = c;
    else if (c != path_column) {
      group_columns.push_back(c);
      m.group_columns.push_back(name);
    }
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (folder / p).string();
  };
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& row = csv.rows[r];
    ManifestTrial t;
    t.line = csv.lines[r];
    if (row[path_column].empty()) {
      throw InputError(path + ":" + std::to_string(t.line) + ": column 'path': empty");
    }
    t.path = resolve(row[path_column]);
    if (config_column && !row[*config_column].empty()) t.config = resolve(row[*config_column]);
    if (fps_column && !row[*fps_column].empty()) {
      const double fps = csv.number(r, *fps_column);
      if (!(fps > 0)) {
        throw InputError(path + ":" + std::to_string(t.line) + ": column 'fps': must be > 0");
      }
      t.fps = fps;
    }
    for (std::size_t c : group_columns) t.groups.push_back(row[c]);
    m.trials.push_back(std::move(t));
  }
  if (m.trials.empty()) throw InputError(path + ": the manifest lists no trials");
  return m;
}

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const auto& [name, value] : report_metrics(TrialReport{})) names.push_back(name);
  return names;
}

std::vector<BatchRow> run_batch(const Manifest& manifest, const std::vector<std::string>& overrides,
                                const std::function<void()>& on_trial,
                                const io::TaskRunner& tasks) {
  // A trial's outcome as bytes: ok, error, then each metric and label by name.
  const auto evaluate = [&manifest, &overrides](std::size_t index) {
    io::ByteWriter out;
    try {
      const TrialReport report = run_one(manifest.trials[index], overrides);
      out.count(1);
      out.text("");
      for (const auto& [name, value] : report_metrics(report)) out.number(value);
      for (const auto& [name, value] : report_labels(report)) out.text(value);
    } catch (const std::exception& e) {
      out = io::ByteWriter();
      out.count(0);
      out.text(e.what());
    }
    return out.take();
  };
  if (!tasks.collects()) {
    tasks.run(manifest.trials.size(), {}, evaluate, {});
    return {};
  }
  std::vector<BatchRow> rows(manifest.trials.size());
  tasks.run(rows.size(), {}, evaluate, [&](std::size_t index, std::string bytes) {
    BatchRow& row = rows[index];
    row.trial = manifest.trials[index];
    row.metrics = report_metrics(TrialReport{});
    row.labels = report_labels(TrialReport{});
    io::ByteReader in(bytes);
    row.ok = in.count() == 1;
    row.error = in.text();
    for (auto& [name, value] : row.metrics) {
      value = row.ok ? in.number() : std::numeric_limits<double>::quiet_NaN();
    }
    for (auto& [name, value] : row.labels) value = row.ok ? in.text() : std::string();
    in.finish();
    if (on_trial) on_trial();
  });
  return rows;
}

std::vector<GroupSummary> group_summaries(const Manifest& manifest,
                                          const std::vector<BatchRow>& rows) {
  std::vector<GroupSummary> out;
  const auto names = metric_names();
  for (std::size_t g = 0; g < manifest.group_columns.size(); ++g) {
    std::map<std::string, std::vector<std::size_t>> members;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].ok) members[rows[r].trial.groups[g]].push_back(r);
    }
    for (const auto& [group, indices] : members) {
      for (std::size_t m = 0; m < names.size(); ++m) {
        std::vector<double> values;
        for (std::size_t r : indices) values.push_back(rows[r].metrics[m].second);
        out.push_back({manifest.group_columns[g], group, names[m], stats::summarize(values)});
      }
    }
  }
  return out;
}

std::vector<GroupComparison> compare_groups(const Manifest& manifest,
                                            const std::vector<BatchRow>& rows,
                                            const std::string& metric, const std::string& column) {
  const std::vector<double> values = column_values(manifest, rows, metric);
  const std::size_t g = group_index(manifest, column);
  std::map<std::string, std::vector<double>> groups;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].ok) groups[rows[r].trial.groups[g]].push_back(values[r]);
  }
  std::vector<GroupComparison> out;
  for (auto a = groups.begin(); a != groups.end(); ++a) {
    for (auto b = std::next(a); b != groups.end(); ++b) {
      GroupComparison c{metric,
                        column,
                        a->first,
                        b->first,
                        stats::summarize(a->second),
                        stats::summarize(b->second),
                        {},
                        {}};
      if (c.a.n >= 2 && c.b.n >= 2) {
        c.student = stats::student_t_test(a->second, b->second);
        c.welch = stats::welch_t_test(a->second, b->second);
      } else {  // no test: every number of it undefined, none a 0 that reads as a result
        constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
        c.student = c.welch = stats::TestResult{kNaN, kNaN, kNaN};
      }
      out.push_back(c);
    }
  }
  return out;
}

stats::Correlation correlate(const Manifest& manifest, const std::vector<BatchRow>& rows,
                             const std::string& first, const std::string& second) {
  return stats::pearson(column_values(manifest, rows, first),
                        column_values(manifest, rows, second));
}

}  // namespace undulate::kinematics
