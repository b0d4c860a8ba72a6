#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace undulate::io {

/// What produced a result: recorded in every JSON and CSV file undulate writes.
struct RunInfo {
  std::string command_line;
  /// The full resolved parameters (every value used, defaults included).
  nlohmann::json parameters = nlohmann::json::object();
};

/// A named column and its unit ("BL", "rad", "1" for dimensionless, …).
struct Column {
  std::string name;
  std::string unit;
};

/// {"undulate_version", "command_line", "parameters"}: the header of every JSON result.
nlohmann::json provenance(const RunInfo& run);

/// Writes JSON (2-space indent, keys in insertion-independent sorted order) atomically.
void write_json(const std::filesystem::path& target, const nlohmann::json& document);

/// Writes a numeric table as CSV atomically. The first lines are comments ("# ") giving the
/// version, the command line and each column's unit; then the header row and one row per record.
/// Numbers are written in shortest round-trip form, so output is deterministic.
void write_csv(const std::filesystem::path& target, const std::vector<Column>& columns,
               const std::vector<std::vector<double>>& rows, const RunInfo& run);

/// Fills row `r` of a numeric table: one value per column. Called from several threads at once
/// (blocks of rows are formatted in parallel): it must only read shared state.
using CsvRowFiller = std::function<void(std::size_t r, std::span<double> values)>;

/// The same for `rows` rows filled one at a time by `fill_row`, without the table in memory.
/// `alongside`, if given, is the caller's own work overlapped with the formatting: the calling
/// thread runs it while the process's other OpenMP threads start on the rows, then joins them. Its
/// own OpenMP regions run on the calling thread alone; it may read what `fill_row` reads, not
/// change it. If it throws, no file is written and its exception is rethrown (before any row's).
void write_csv(const std::filesystem::path& target, const std::vector<Column>& columns,
               std::size_t rows, const CsvRowFiller& fill_row, const RunInfo& run,
               const std::function<void()>& alongside = {});

/// The same for a table of text cells (quoted where they hold commas or quotes).
void write_csv_text(const std::filesystem::path& target, const std::vector<Column>& columns,
                    const std::vector<std::vector<std::string>>& rows, const RunInfo& run);

/// The columns and units as JSON, for the JSON file that describes a CSV.
nlohmann::json describe_columns(const std::vector<Column>& columns);

/// ComputationError "WHAT is nan" (or inf) unless `value` is finite: for results that must be
/// numbers, checked where the computation ends (NaN stays legitimate for "no value" columns).
void require_finite(double value, const std::string& what);

/// The key path ("displacement.exact[2]") of the first non-finite number in a JSON document, or
/// "" when all are finite. nlohmann::json keeps NaN and infinities as numbers until dumped.
std::string first_non_finite(const nlohmann::json& document, const std::string& path = "");

/// Shortest round-trip decimal form of a double ("nan" and "inf" spelled out).
std::string format_double(double value);

}  // namespace undulate::io
