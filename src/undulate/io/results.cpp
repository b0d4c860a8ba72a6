#include "undulate/io/results.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"
#include "undulate/io/atomic_file.hpp"

namespace undulate::io {

nlohmann::json provenance(const RunInfo& run) {
  return {{"undulate_version", kVersion},
          {"command_line", run.command_line},
          {"parameters", run.parameters}};
}

void write_json(const std::filesystem::path& target, const nlohmann::json& document) {
  write_file_atomically(target, document.dump(2) + "\n");
}

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw ComputationError(what + " is " + format_double(value));
}

std::string first_non_finite(const nlohmann::json& document, const std::string& path) {
  if (document.is_number_float()) {
    return std::isfinite(document.get<double>()) ? "" : (path.empty() ? "value" : path);
  }
  if (document.is_object()) {
    for (const auto& [key, value] : document.items()) {
      const std::string found = first_non_finite(value, path.empty() ? key : path + "." + key);
      if (!found.empty()) return found;
    }
  }
  if (document.is_array()) {
    for (std::size_t i = 0; i < document.size(); ++i) {
      const std::string found = first_non_finite(document[i], path + "[" + std::to_string(i) + "]");
      if (!found.empty()) return found;
    }
  }
  return "";
}

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  UNDULATE_ASSERT(result.ec == std::errc(), "to_chars failed");
  return std::string(buffer, result.ptr);
}

nlohmann::json describe_columns(const std::vector<Column>& columns) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : columns) list.push_back({{"name", c.name}, {"unit", c.unit}});
  return list;
}

namespace {

std::string quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void write_csv_text(const std::filesystem::path& target, const std::vector<Column>& columns,
                    const std::vector<std::vector<std::string>>& rows, const RunInfo& run) {
  AtomicFile file(target);
  std::ostream& out = file.stream();
  out << "# undulate " << kVersion << "\n# command: " << run.command_line << "\n# units:";
  for (const auto& c : columns) out << ' ' << c.name << '[' << c.unit << ']';
  out << '\n';
  for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << quoted(columns[j].name);
  out << '\n';
  for (const auto& row : rows) {
    UNDULATE_ASSERT(row.size() == columns.size(), "CSV row width differs from the header");
    for (std::size_t j = 0; j < row.size(); ++j) out << (j ? "," : "") << quoted(row[j]);
    out << '\n';
  }
  file.commit();
}

void write_csv(const std::filesystem::path& target, const std::vector<Column>& columns,
               const std::vector<std::vector<double>>& rows, const RunInfo& run) {
  std::vector<std::vector<std::string>> text;
  text.reserve(rows.size());
  for (const auto& row : rows) {
    std::vector<std::string> cells;
    for (double v : row) cells.push_back(format_double(v));
    text.push_back(std::move(cells));
  }
  write_csv_text(target, columns, text, run);
}

}  // namespace undulate::io
