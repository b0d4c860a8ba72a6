#include "undulate/io/csv_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

std::string_view trimmed(const char* begin, const char* end) {
  while (begin != end && (*begin == ' ' || *begin == '\t')) ++begin;
  while (end != begin && (end[-1] == ' ' || end[-1] == '\t')) --end;
  return {begin, static_cast<std::size_t>(end - begin)};
}

// Splits the line [begin, end) (no '\n') into cells appended to `cells`, in place: unquoting
// and dropping '\r' only ever shorten a cell, so each is rewritten over its own text. A line
// without quotes or '\r' (the common case) is only cut at its commas.
void split_in_place(char* begin, char* end, std::vector<std::string_view>& cells) {
  const auto size = static_cast<std::size_t>(end - begin);
  if (std::memchr(begin, '"', size) == nullptr && std::memchr(begin, '\r', size) == nullptr) {
    for (char* field = begin;;) {
      auto* comma =
          static_cast<char*>(std::memchr(field, ',', static_cast<std::size_t>(end - field)));
      if (comma == nullptr) {
        cells.push_back(trimmed(field, end));
        return;
      }
      cells.push_back(trimmed(field, comma));
      field = comma + 1;
    }
  }
  char* out = begin;
  char* field = begin;
  bool quoted = false;
  for (const char* in = begin; in != end; ++in) {
    const char c = *in;
    if (quoted) {
      if (c == '"' && in + 1 != end && in[1] == '"') {
        *out++ = '"';
        ++in;
      } else if (c == '"') {
        quoted = false;
      } else {
        *out++ = c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(trimmed(field, out));
      field = ++out;  // `out` never passes `in`: the comma's own byte is free
    } else if (c != '\r') {
      *out++ = c;
    }
  }
  cells.push_back(trimmed(field, out));
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::string text = line;
  std::vector<std::string_view> cells;
  split_in_place(text.data(), text.data() + text.size(), cells);
  return {cells.begin(), cells.end()};
}

CsvReader::CsvReader(const std::string& path, bool skip_comments)
    : in_(open_text_input(path)), skip_comments_(skip_comments), buffer_(std::size_t{1} << 18) {}

void CsvReader::refill() {
  std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
  end_ -= begin_;
  begin_ = 0;
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
  const std::size_t room = buffer_.size() - end_;
  in_.read(buffer_.data() + end_, static_cast<std::streamsize>(room));
  const auto got = static_cast<std::size_t>(in_.gcount());
  end_ += got;
  at_end_ = got < room;
}

bool CsvReader::next() {
  for (;;) {
    char* const data = buffer_.data();
    auto* newline = static_cast<char*>(std::memchr(data + begin_, '\n', end_ - begin_));
    if (newline == nullptr && !at_end_) {
      refill();
      continue;
    }
    if (newline == nullptr && begin_ == end_) return false;
    char* const line_begin = data + begin_;
    char* const line_end = newline != nullptr ? newline : data + end_;
    begin_ = static_cast<std::size_t>(line_end - data) + (newline != nullptr ? 1 : 0);
    ++line_;
    const bool blank =
        line_begin == line_end || (line_end - line_begin == 1 && *line_begin == '\r');
    if (blank || (skip_comments_ && *line_begin == '#')) continue;
    cells_.clear();
    split_in_place(line_begin, line_end, cells_);
    return true;
  }
}

std::ifstream open_text_input(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status))
    throw InputError(path + ": cannot open the file (no such file)");
  if (fs::is_directory(status)) throw InputError(path + ": is a directory, not a file");
  if (!fs::is_regular_file(status)) {
    throw InputError(path +
                     ": not a regular file (a device, FIFO or socket); save the data to a file");
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (!error && size > kMaxTextInputBytes) {
    throw InputError(path + ": " + std::to_string(size) + " bytes, larger than the " +
                     std::to_string(kMaxTextInputBytes >> 20) + " MiB undulate reads as text");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file (permission denied?)");
  char head[4] = {};
  in.read(head, 4);
  const auto got = static_cast<std::size_t>(in.gcount());
  const std::string start(head, got);
  in.clear();
  const auto starts = [&](const char* bytes, std::size_t n) {
    return got >= n && start.compare(0, n, std::string(bytes, n)) == 0;
  };
  if (starts("\xFF\xFE\0\0", 4) || starts("\0\0\xFE\xFF", 4)) {
    throw InputError(path + ": UTF-32 encoded text; save it as UTF-8");
  }
  if (starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2)) {
    throw InputError(path + ": UTF-16 encoded text; save it as UTF-8");
  }
  in.seekg(starts("\xEF\xBB\xBF", 3) ? 3 : 0);
  return in;
}

bool parse_double(std::string_view text, double& value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
}

std::size_t CsvDocument::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw InputError(path + ":" + std::to_string(header_line) + ": missing column '" + name + "'");
}

double CsvDocument::number(std::size_t row, std::size_t column) const {
  double value = 0.0;
  const std::string& cell = rows[row][column];
  if (!parse_double(cell, value)) {
    throw InputError(path + ":" + std::to_string(lines[row]) + ": column '" + header[column] +
                     "': expected a finite number, got '" + cell + "'");
  }
  return value;
}

CsvDocument read_csv(const std::string& path) {
  CsvReader reader(path, true);
  if (!reader.next()) throw InputError(path + ":1: empty file (no header row)");
  CsvDocument doc;
  doc.path = path;
  doc.header.assign(reader.cells().begin(), reader.cells().end());
  doc.header_line = reader.line();
  while (reader.next()) {
    const auto fields = reader.cells();
    if (fields.size() != doc.header.size()) {
      throw InputError(path + ":" + std::to_string(reader.line()) + ": expected " +
                       std::to_string(doc.header.size()) + " fields as in the header, got " +
                       std::to_string(fields.size()));
    }
    doc.rows.emplace_back(fields.begin(), fields.end());
    doc.lines.push_back(reader.line());
  }
  return doc;
}

}  // namespace undulate::io
