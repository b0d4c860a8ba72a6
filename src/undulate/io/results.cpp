#include "undulate/io/results.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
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
               std::size_t rows, const CsvRowFiller& fill_row, const RunInfo& run,
               const std::function<void()>& alongside) {
  // Numbers never need quotes: blocks of rows are formatted straight into each thread's buffer,
  // in parallel, and each is written as soon as the blocks before it are, in order.
  constexpr std::size_t kBlockRows = 256;
  const std::size_t width = 33 * columns.size() + 1;
  const auto blocks = static_cast<long>((rows + kBlockRows - 1) / kBlockRows);
  AtomicFile file(target);
  std::ostream& out = file.stream();
  write_csv_header(out, columns, run);
  // The first failure in row order is the one rethrown, as when written serially; the blocks
  // after it are neither formatted (once it is known) nor written.
  std::exception_ptr failure;
  std::exception_ptr alongside_failure;
  std::atomic<bool> failed{false};
  // A block's room for the longest rows, for each thread: reserved by this thread (whose heap a
  // process may back with huge pages, cli's grow_heap_in_huge_pages) and touched only as far as
  // the rows take.
  std::vector<std::string> buffers(static_cast<std::size_t>(omp_get_max_threads()));
  for (std::string& buffer : buffers) buffer.reserve(kBlockRows * width);
  const int threads = static_cast<int>(buffers.size());
#pragma omp parallel num_threads(threads)
  {
    // On the calling thread: its heap, not a worker's, serves what `alongside` allocates.
    if (alongside) {
#pragma omp masked
      {
        omp_set_num_threads(1);  // this implicit task's regions only
        try {
          alongside();
        } catch (...) {
          alongside_failure = std::current_exception();
          failed.store(true, std::memory_order_relaxed);
        }
      }
    }
    std::string& block = buffers[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for ordered schedule(dynamic, 1)
    for (long b = 0; b < blocks; ++b) {
      const std::size_t first = static_cast<std::size_t>(b) * kBlockRows;
      const std::size_t last = std::min(rows, first + kBlockRows);
      std::exception_ptr own;
      block.clear();
      if (!failed.load(std::memory_order_relaxed)) {
        try {
          std::vector<double> values(columns.size());
          std::vector<char> line(width);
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
          own = std::current_exception();
        }
      }
#pragma omp ordered
      {
        if (own && !failure) {
          failure = own;
          failed.store(true, std::memory_order_relaxed);
        }
        if (!failure) out << block;
      }
    }
  }
  if (alongside_failure) std::rethrow_exception(alongside_failure);
  if (failure) std::rethrow_exception(failure);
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
