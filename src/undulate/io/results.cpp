#include "undulate/io/results.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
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

namespace {

// Writes the shortest round-trip form of `value` at `out` (room for 32 chars); returns the end.
char* put_double(char* out, double value) {
  const auto put = [out](const char* text, std::size_t n) { return std::copy_n(text, n, out); };
  if (std::isnan(value)) return put("nan", 3);
  if (std::isinf(value)) return value > 0 ? put("inf", 3) : put("-inf", 4);
  const auto result = std::to_chars(out, out + 32, value);
  UNDULATE_ASSERT(result.ec == std::errc(), "to_chars failed");
  return result.ptr;
}

}  // namespace

std::string format_double(double value) {
  char buffer[32];
  return std::string(buffer, put_double(buffer, value));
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

namespace {

void write_csv_header(std::ostream& out, const std::vector<Column>& columns, const RunInfo& run) {
  out << "# undulate " << kVersion << "\n# command: " << run.command_line << "\n# units:";
  for (const auto& c : columns) out << ' ' << c.name << '[' << c.unit << ']';
  out << '\n';
  for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << quoted(columns[j].name);
  out << '\n';
}

}  // namespace

void write_csv_text(const std::filesystem::path& target, const std::vector<Column>& columns,
                    const std::vector<std::vector<std::string>>& rows, const RunInfo& run) {
  AtomicFile file(target);
  std::ostream& out = file.stream();
  write_csv_header(out, columns, run);
  for (const auto& row : rows) {
    UNDULATE_ASSERT(row.size() == columns.size(), "CSV row width differs from the header");
    for (std::size_t j = 0; j < row.size(); ++j) out << (j ? "," : "") << quoted(row[j]);
    out << '\n';
  }
  file.commit();
}

void write_csv(const std::filesystem::path& target, const std::vector<Column>& columns,
               std::size_t rows, const CsvRowFiller& fill_row, const RunInfo& run) {
  // Numbers never need quotes: blocks of rows are formatted straight into buffers, a group of
  // blocks in parallel, and written in order.
  constexpr std::size_t kBlockRows = 256;
  constexpr std::size_t kGroupBlocks = 16;
  const std::size_t width = 33 * columns.size() + 1;
  // Room for the longest rows, reserved here and touched only as far as the threads write.
  std::vector<std::string> blocks(kGroupBlocks);
  for (std::string& block : blocks) block.reserve(kBlockRows * width);
  // Each block's failure, so that the first row's is the one rethrown, as when written serially.
  std::vector<std::exception_ptr> failures(kGroupBlocks);
  AtomicFile file(target);
  std::ostream& out = file.stream();
  write_csv_header(out, columns, run);
  for (std::size_t group = 0; group < rows; group += kGroupBlocks * kBlockRows) {
    const auto count =
        static_cast<int>(std::min(kGroupBlocks, (rows - group + kBlockRows - 1) / kBlockRows));
#pragma omp parallel for schedule(static)
    for (int b = 0; b < count; ++b) {
      const std::size_t first = group + static_cast<std::size_t>(b) * kBlockRows;
      const std::size_t last = std::min(rows, first + kBlockRows);
      std::string& block = blocks[static_cast<std::size_t>(b)];
      try {
        std::vector<double> values(columns.size());
        std::vector<char> line(width);
        block.clear();
        for (std::size_t r = first; r < last; ++r) {
          fill_row(r, values);
          char* p = line.data();
          for (std::size_t j = 0; j < values.size(); ++j) {
            if (j > 0) *p++ = ',';
            p = put_double(p, values[j]);
          }
          *p++ = '\n';
          block.append(line.data(), p);
        }
      } catch (...) {
        failures[static_cast<std::size_t>(b)] = std::current_exception();
      }
    }
    for (auto& failure : failures) {
      if (failure) std::rethrow_exception(failure);
    }
    for (int b = 0; b < count; ++b) out << blocks[static_cast<std::size_t>(b)];
  }
  file.commit();
}

void write_csv(const std::filesystem::path& target, const std::vector<Column>& columns,
               const std::vector<std::vector<double>>& rows, const RunInfo& run) {
  for (const auto& row : rows) {
    UNDULATE_ASSERT(row.size() == columns.size(), "CSV row width differs from the header");
  }
  write_csv(
      target, columns, rows.size(),
      [&rows](std::size_t r, std::span<double> values) {
        std::copy(rows[r].begin(), rows[r].end(), values.begin());
      },
      run);
}

}  // namespace undulate::io
