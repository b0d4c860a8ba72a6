#include "undulate/io/results.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <sstream>

#include <dragonbox/dragonbox.h>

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

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// memcpy, not std::copy_n: GCC called memmove for copy_n of two chars (a quarter of the time).
void put_pair(char* at, std::uint32_t pair) {
  std::memcpy(at, kDigitPairs + 2 * pair, 2);
}

// The decimal digits of `number`, the last one just before `end`.
void put_digits(char* end, std::uint64_t number) {
  for (; number >= 100'000'000; number /= 100'000'000, end -= 8) {
    const auto eight = static_cast<std::uint32_t>(number % 100'000'000);
    put_pair(end - 8, eight / 10000 / 100);
    put_pair(end - 6, eight / 10000 % 100);
    put_pair(end - 4, eight % 10000 / 100);
    put_pair(end - 2, eight % 100);
  }
  auto rest = static_cast<std::uint32_t>(number);
  for (; rest >= 100; rest /= 100, end -= 2) put_pair(end - 2, rest % 100);
  if (rest >= 10) {
    put_pair(end - 2, rest);
  } else {
    end[-1] = static_cast<char>('0' + rest);
  }
}

int digit_count(std::uint64_t number) {
  static constexpr auto kPowers = [] {
    std::array<std::uint64_t, 20> powers{};
    std::uint64_t power = 1;
    for (auto& p : powers) {
      p = power;
      power *= 10;  // past 10¹⁹ it wraps, unused
    }
    return powers;
  }();
  // bits · log₁₀ 2, low by at most 1
  const int estimate = (static_cast<int>(std::bit_width(number)) * 1233) >> 12;
  return estimate + (number >= kPowers[static_cast<std::size_t>(estimate)] ? 1 : 0);
}

// Writes the shortest round-trip form of `value` at `out` (room for 32 chars); returns the end.
// The text is std::to_chars's (the shorter of the fixed and scientific forms, fixed on a tie), its
// digits from Dragonbox's to_decimal: 0.7x to_chars's time a number (docs/performance.md ¹⁹;
// tests/io/results_test.cpp compares the two).
char* put_double(char* out, double value) {
  const auto put = [out](const char* text, std::size_t n) { return std::copy_n(text, n, out); };
  if (std::isnan(value)) return put("nan", 3);
  if (std::isinf(value)) return value > 0 ? put("inf", 3) : put("-inf", 4);
  if (value == 0.0) return std::signbit(value) ? put("-0", 2) : put("0", 1);
  // value = ±significand · 10^exponent, the significand without trailing zeros.
  const auto decimal = jkj::dragonbox::to_decimal(value, jkj::dragonbox::policy::sign::ignore);
  if (decimal.exponent > 0) {  // integers ending in zeros, rare in results: to_chars's own
    const auto result = std::to_chars(out, out + 32, value);
    UNDULATE_ASSERT(result.ec == std::errc(), "to_chars failed");
    return result.ptr;
  }
  if (std::signbit(value)) *out++ = '-';
  const std::uint64_t significand = decimal.significand;
  const int digits = digit_count(significand);
  const int point = digits + decimal.exponent;  // value = ±0.d₁d₂… · 10^point
  const int power = point - 1;                  // value = ±d₁.d₂… · 10^power
  const int power_digits = std::abs(power) >= 100 ? 3 : 2;
  const int scientific_length = digits + (digits > 1 ? 1 : 0) + 2 + power_digits;
  const int fixed_length =
      decimal.exponent == 0 ? digits : (point > 0 ? digits + 1 : 2 - decimal.exponent);
  if (fixed_length <= scientific_length) {
    if (decimal.exponent == 0) {
      put_digits(out + digits, significand);
    } else if (point > 0) {  // ddd.ddd: the digits one place on, then the integer part back
      put_digits(out + digits + 1, significand);
      for (int i = 0; i < point; ++i) out[i] = out[i + 1];
      out[point] = '.';
    } else {  // 0.000ddd, with at most 3 zeros (with more the scientific form is shorter)
      std::memcpy(out, "0.000", 5);
      put_digits(out + fixed_length, significand);
    }
    return out + fixed_length;
  }
  // d.ddde-pp: the digits one place on, d back. Only below 1 (point ≤ 0): with the exponent at
  // most 0, a larger value's fixed form is never the longer.
  UNDULATE_ASSERT(power < 0, "the scientific form of a value at or above 1");
  put_digits(out + digits + 1, significand);
  out[0] = out[1];
  char* end = out + 1;
  if (digits > 1) {
    *end = '.';
    end += digits;
  }
  *end++ = 'e';
  *end++ = '-';
  const int magnitude = -power;
  if (magnitude >= 100) *end++ = static_cast<char>('0' + magnitude / 100);
  put_pair(end, static_cast<std::uint32_t>(magnitude % 100));
  return end + 2;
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
  // A block's room for the longest rows, for each thread: allocated uninitialised by this thread
  // (whose heap a process may back with huge pages, cli's grow_heap_in_huge_pages) and touched only
  // as far as the rows take.
  std::vector<std::unique_ptr<char[]>> buffers(static_cast<std::size_t>(omp_get_max_threads()));
  for (auto& buffer : buffers) buffer = std::make_unique_for_overwrite<char[]>(kBlockRows * width);
  const int threads = static_cast<int>(buffers.size());
#pragma omp parallel num_threads(threads)
  {
    // On the calling thread: its heap, not a worker's, serves what `alongside` allocates.
    if (alongside) {
#pragma omp masked
      {
        omp_set_num_threads(1);  // this implicit task's regions only
        alongside_failure = failure_of(alongside);
        if (alongside_failure) failed.store(true, std::memory_order_relaxed);
      }
    }
    char* const block = buffers[static_cast<std::size_t>(omp_get_thread_num())].get();
#pragma omp for ordered schedule(dynamic, 1)
    for (long b = 0; b < blocks; ++b) {
      const std::size_t first = static_cast<std::size_t>(b) * kBlockRows;
      const std::size_t last = std::min(rows, first + kBlockRows);
      std::exception_ptr own;
      char* end = block;
      if (!failed.load(std::memory_order_relaxed)) {
        own = failure_of([&] {
          std::vector<double> values(columns.size());
          for (std::size_t r = first; r < last; ++r) {
            fill_row(r, values);
            for (std::size_t j = 0; j < values.size(); ++j) {
              if (j > 0) *end++ = ',';
              end = put_double(end, values[j]);
            }
            *end++ = '\n';
          }
        });
      }
#pragma omp ordered
      {
        if (own && !failure) {
          failure = own;
          failed.store(true, std::memory_order_relaxed);
        }
        if (!failure) out.write(block, end - block);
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
