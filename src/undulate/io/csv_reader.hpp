#pragma once

#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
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

/// A CSV file read row by row through one buffer (a file is never held whole): each row's cells
/// are views into it (quotes removed, '\r' dropped, spaces and tabs trimmed, as split_csv_line
/// does), valid until the next row. Blank lines are skipped, and lines starting with '#' when
/// `skip_comments`.
class CsvReader {
 public:
  /// Opens `path` with open_text_input's checks.
  CsvReader(const std::string& path, bool skip_comments);
  /// Moves to the next row; false at the end of the file.
  bool next();
  std::span<const std::string_view> cells() const { return cells_; }
  /// The file's line number (1-based) of the current row.
  int line() const { return line_; }

 private:
  // Reads more of the file after the unread bytes (moved to the front; the buffer grows when one
  // line fills it).
  void refill();

  std::ifstream in_;
  bool skip_comments_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool at_end_ = false;
  std::vector<std::string_view> cells_;
  int line_ = 0;
};

/// The largest text input undulate reads (bytes): a bound on what a file can make it allocate.
constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{1} << 30;

/// Opens a text input (CSV, TOML) for reading, positioned after a UTF-8 byte-order mark if there
/// is one. InputError naming the file when it is missing, a directory, not a regular file (a
/// device such as /dev/zero, a FIFO), larger than kMaxTextInputBytes, or UTF-16/UTF-32 encoded.
std::ifstream open_text_input(const std::string& path);

/// Parses a whole string as a finite double (an optional leading '+' allowed); false when it is
/// not one.
bool parse_double(std::string_view text, double& value);

}  // namespace undulate::io
