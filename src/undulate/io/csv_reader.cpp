#include "undulate/io/csv_reader.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "undulate/core/error.hpp"

namespace undulate::io {
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  for (auto& f : fields) {
    const auto begin = f.find_first_not_of(" \t");
    const auto end = f.find_last_not_of(" \t");
    f = begin == std::string::npos ? std::string() : f.substr(begin, end - begin + 1);
  }
  return fields;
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

bool parse_double(const std::string& text, double& value) {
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
  std::ifstream in = open_text_input(path);
  CsvDocument doc;
  doc.path = path;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    auto fields = split_csv_line(line);
    if (doc.header.empty()) {
      doc.header = std::move(fields);
      doc.header_line = number;
      continue;
    }
    if (fields.size() != doc.header.size()) {
      throw InputError(path + ":" + std::to_string(number) + ": expected " +
                       std::to_string(doc.header.size()) + " fields as in the header, got " +
                       std::to_string(fields.size()));
    }
    doc.rows.push_back(std::move(fields));
    doc.lines.push_back(number);
  }
  if (doc.header.empty()) throw InputError(path + ":1: empty file (no header row)");
  return doc;
}

}  // namespace undulate::io
