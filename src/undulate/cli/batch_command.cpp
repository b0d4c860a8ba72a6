#include <iostream>
#include <map>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/io/results.hpp"
#include "undulate/kinematics/batch.hpp"
#include "undulate/kinematics/trial.hpp"

namespace undulate::cli {
namespace {

std::pair<std::string, std::string> split_pair(const std::string& text, const std::string& flag) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw InputError(flag + " " + text + ": expected A:B");
  }
  return {text.substr(0, colon), text.substr(colon + 1)};
}

nlohmann::json test_json(const stats::TestResult& t) {
  return {{"t", t.statistic}, {"df", t.df}, {"p", t.p}};
}

void write_tables(const kinematics::Manifest& manifest,
                  const std::vector<kinematics::BatchRow>& rows, const std::filesystem::path& out,
                  const io::RunInfo& run) {
  std::vector<io::Column> columns = {{"line", "1"}, {"path", "text"}};
  for (const auto& g : manifest.group_columns) columns.push_back({g, "text"});
  columns.push_back({"status", "text"});
  columns.push_back({"error", "text"});
  const auto names = kinematics::metric_names();
  for (const auto& n : names) columns.push_back({n, "see docs/coordination.md"});
  for (const auto& [label, value] : kinematics::report_labels(kinematics::TrialReport{})) {
    columns.push_back({label, "text"});
  }
  std::vector<std::vector<std::string>> table;
  for (const auto& row : rows) {
    std::vector<std::string> cells = {std::to_string(row.trial.line), row.trial.path};
    cells.insert(cells.end(), row.trial.groups.begin(), row.trial.groups.end());
    cells.push_back(row.ok ? "ok" : "error");
    cells.push_back(row.error);
    for (const auto& [name, value] : row.metrics) cells.push_back(io::format_double(value));
    for (const auto& [name, value] : row.labels) cells.push_back(value);
    table.push_back(std::move(cells));
  }
  io::write_csv_text(out / "trials.csv", columns, table, run);
  std::vector<std::vector<std::string>> groups;
  for (const auto& g : kinematics::group_summaries(manifest, rows)) {
    groups.push_back({g.column, g.group, g.metric, std::to_string(g.summary.n),
                      io::format_double(g.summary.mean), io::format_double(g.summary.sd)});
  }
  io::write_csv_text(out / "groups.csv",
                     {{"column", "text"},
                      {"group", "text"},
                      {"metric", "text"},
                      {"n", "1"},
                      {"mean", "metric"},
                      {"sd", "metric"}},
                     groups, run);
}

}  // namespace

Command batch_command() {
  return {"batch",
          "analyse a manifest of trials: per-trial table, group summaries, t-tests, Pearson",
          [](CLI::App& app, const GlobalOptions& global) {
            struct Arguments {
              std::string manifest;
              std::string out = "results/batch";
              std::vector<std::string> overrides;
              std::vector<std::string> compare;
              std::vector<std::string> correlate;
            };
            auto args = std::make_shared<Arguments>();
            app.add_option(
                   "MANIFEST", args->manifest,
                   "CSV with a 'path' column, optional 'config' and 'fps', and grouping columns")
                ->required();
            app.add_option("--out", args->out, "output folder")->capture_default_str();
            app.add_option("--set", args->overrides, "override a value of every trial's config")
                ->allow_extra_args(false);
            app.add_option("--compare", args->compare,
                           "METRIC:COLUMN — Student and Welch t-tests between the column's groups")
                ->allow_extra_args(false);
            app.add_option("--correlate", args->correlate,
                           "A:B — Pearson's rho between two metrics or numeric columns")
                ->allow_extra_args(false);
            return [args, &global] {
              const kinematics::Manifest manifest = kinematics::read_manifest(args->manifest);
              // A bad --set is a usage error of the whole batch (exit 2), not of every trial: check
              // it once against the trial schema before any trial runs.
              {
                io::ConfigDocument defaults = kinematics::open_trial_document("", args->overrides);
                kinematics::read_trial_config(defaults);
              }
              std::vector<std::pair<std::string, std::string>> comparisons, correlations;
              for (const auto& c : args->compare) comparisons.push_back(split_pair(c, "--compare"));
              for (const auto& c : args->correlate)
                correlations.push_back(split_pair(c, "--correlate"));
              if (!global.root) {  // another rank of an MPI job: run what the first hands out
                kinematics::run_batch(manifest, args->overrides, {}, *global.tasks);
                return;
              }
              io::RunInfo run{global.command_line,
                              {{"manifest", args->manifest},
                               {"set", args->overrides},
                               {"compare", args->compare},
                               {"correlate", args->correlate}}};
              io::OutputSet output(args->out);
              const std::filesystem::path out = output.folder();
              io::Progress progress("batch", manifest.trials.size(), !global.quiet);
              const auto rows = kinematics::run_batch(
                  manifest, args->overrides, [&progress] { progress.advance(); }, *global.tasks);
              progress.finish();
              nlohmann::json tests = {{"comparisons", nlohmann::json::array()},
                                      {"correlations", nlohmann::json::array()}};
              for (const auto& [metric, column] : comparisons) {
                for (const auto& c : kinematics::compare_groups(manifest, rows, metric, column)) {
                  tests["comparisons"].push_back({{"metric", c.metric},
                                                  {"column", c.column},
                                                  {"groups", {c.group_a, c.group_b}},
                                                  {"n", {c.a.n, c.b.n}},
                                                  {"mean", {c.a.mean, c.b.mean}},
                                                  {"sd", {c.a.sd, c.b.sd}},
                                                  {"student", test_json(c.student)},
                                                  {"welch", test_json(c.welch)}});
                }
              }
              for (const auto& [a, b] : correlations) {
                stats::Correlation c;
                try {  // the library says what the pair lacks; the CLI names the pair
                  c = kinematics::correlate(manifest, rows, a, b);
                } catch (const InputError& error) {
                  throw InputError("--correlate " + a + ":" + b + ": " + error.what());
                }
                tests["correlations"].push_back(
                    {{"x", a}, {"y", b}, {"n", c.n}, {"pearson_rho", c.rho}, {"p", c.p}});
              }
              write_tables(manifest, rows, out, run);
              int failed = 0;
              std::map<std::string, int> quality;
              for (const auto& row : rows) {
                for (const auto& [label, value] : row.labels) {
                  if (label == "quality" && row.ok) ++quality[value];
                }
                if (!row.ok) {
                  ++failed;
                  std::cerr << "undulate: trial failed: " << args->manifest << ":" << row.trial.line
                            << ": " << name_set_flags(row.error, args->overrides) << '\n';
                }
              }
              nlohmann::json summary = io::provenance(run);
              summary["trials"] = rows.size();
              summary["failed"] = failed;
              summary["quality"] = quality;
              summary["tests"] = tests;
              summary["files"] = {{"trials.csv", "one row per trial, its status and every value"},
                                  {"groups.csv", "mean, sd, n of every metric per group"}};
              io::write_json(out / "batch.json", summary);
              output.commit();
              if (failed == static_cast<int>(rows.size())) {
                throw ComputationError("every trial of " + args->manifest + " failed (" +
                                       std::to_string(failed) + " of " + std::to_string(failed) +
                                       "); trials.csv gives each error");
              }
              std::cout << tests.dump() << '\n';
            };
          },
          true};
}

}  // namespace undulate::cli
