#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace undulate::io {

/// A CSV file read as text: a header row and data rows, with the file's line number of each row
/// kept for messages. Lines starting with '#' and blank lines are skipped.
struct CsvDocument {
  std::string path;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;

  /// Index of a named column; InputError "PATH:LINE: missing column 'NAME'" when absent.
  std::size_t column(const std::string& name) const;
  /// The cell as a finite number; InputError "PATH:LINE: column 'NAME': ..." otherwise.
  double number(std::size_t row, std::size_t column) const;
};

/// Reads a comma-separated file (quoted fields allowed). InputError when it cannot be opened, has
/// no header, or a row's width differs from the header's.
CsvDocument read_csv(const std::string& path);

/// Splits one CSV line into trimmed fields (double-quoted fields may hold commas).
std::vector<std::string> split_csv_line(const std::string& line);

/// The largest text input undulate reads (bytes): a bound on what a file can make it allocate.
constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{1} << 30;

/// Opens a text input (CSV, TOML) for reading, positioned after a UTF-8 byte-order mark if there
/// is one. InputError naming the file when it is missing, a directory, not a regular file (a
/// device such as /dev/zero, a FIFO), larger than kMaxTextInputBytes, or UTF-16/UTF-32 encoded.
std::ifstream open_text_input(const std::string& path);

/// Parses a whole string as a finite double; false when it is not one.
bool parse_double(const std::string& text, double& value);

}  // namespace undulate::io
