#include "undulate/io/csv_reader.hpp"

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = undulate::tests::test_folder() / ("csv-" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CsvReader, SkipsCommentsAndKeepsLineNumbers) {
  const auto path = write_temp("a.csv", "# meta\nframe,w1,\"w 2\"\n1,0.5,2\n\n2,abc,3\n");
  const auto doc = read_csv(path);
  ASSERT_EQ(doc.rows.size(), 2u);
  EXPECT_EQ(doc.header[2], "w 2");
  EXPECT_DOUBLE_EQ(doc.number(0, doc.column("w1")), 0.5);
  EXPECT_EQ(error_of([&] { doc.number(1, doc.column("w1")); }),
            path + ":5: column 'w1': expected a finite number, got 'abc'");
  EXPECT_EQ(error_of([&] { doc.column("w3"); }), path + ":2: missing column 'w3'");
}

TEST(CsvReader, RaggedRowsAndEmptyFilesAreErrors) {
  EXPECT_EQ(error_of([] { read_csv(write_temp("b.csv", "a,b\n1\n")); }),
            write_temp("b.csv", "a,b\n1\n") + ":2: expected 2 fields as in the header, got 1");
  EXPECT_NE(error_of([] { read_csv(write_temp("c.csv", "")); }).find("empty file"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_csv("/nonexistent/x.csv"); }).find("cannot open"),
            std::string::npos);
}

TEST(CsvReader, ParseDoubleRejectsPartialAndNonFinite) {
  double v = 0;
  EXPECT_TRUE(parse_double("-1.5e3", v));
  EXPECT_DOUBLE_EQ(v, -1500.0);
  EXPECT_FALSE(parse_double("1.5x", v));
  EXPECT_FALSE(parse_double("nan", v));
  EXPECT_FALSE(parse_double("", v));
}

// The splitting rules as first written, one character at a time: the reference the in-place
// splitter must agree with.
std::vector<std::string> reference_split(const std::string& line) {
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
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  for (auto& f : fields) {
    const auto begin = f.find_first_not_of(" \t");
    const auto end = f.find_last_not_of(" \t");
    f = begin == std::string::npos ? std::string() : f.substr(begin, end - begin + 1);
  }
  return fields;
}

TEST(CsvReader, SplitsAsTheReferenceAcrossBufferRefills) {
  // Random rows of quoted and plain cells, '\r', spaces, blank and comment lines; several MiB so
  // that rows straddle the reader's buffer, one line longer than the buffer, no final newline.
  std::mt19937 rng(7);
  const std::string alphabet = "ab1.5-e\" ,\r\t#";
  std::string text;
  std::vector<std::string> lines;
  for (int r = 0; r < 60000; ++r) {
    std::string line;
    const int length = r == 30000 ? 400000 : static_cast<int>(rng() % 60);
    for (int k = 0; k < length; ++k) line += alphabet[rng() % alphabet.size()];
    lines.push_back(line);
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    text += lines[i] + (i + 1 < lines.size() ? "\n" : "");
  const std::string path = write_temp("refill.csv", text);
  for (const bool comments : {false, true}) {
    CsvReader reader(path, comments);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const std::string& line = lines[i];
      if (line.empty() || line == "\r" || (comments && line[0] == '#')) continue;
      ASSERT_TRUE(reader.next()) << "line " << i + 1;
      EXPECT_EQ(reader.line(), static_cast<int>(i + 1));
      const std::vector<std::string> cells(reader.cells().begin(), reader.cells().end());
      ASSERT_EQ(cells, reference_split(line)) << "line " << i + 1;
      ASSERT_EQ(split_csv_line(line), cells);
    }
    EXPECT_FALSE(reader.next());
  }
}

TEST(CsvReader, SkipsAByteOrderMarkAndKeepsCrlfLineNumbers) {
  CsvReader reader(write_temp("bom.csv",
                              "\xEF\xBB\xBF"
                              "a, \"b,c\"\r\n\r\n1,2\r\n"),
                   false);
  ASSERT_TRUE(reader.next());
  EXPECT_EQ(std::vector<std::string>(reader.cells().begin(), reader.cells().end()),
            (std::vector<std::string>{"a", "b,c"}));
  ASSERT_TRUE(reader.next());
  EXPECT_EQ(reader.line(), 3);
  EXPECT_EQ(std::vector<std::string>(reader.cells().begin(), reader.cells().end()),
            (std::vector<std::string>{"1", "2"}));
  EXPECT_FALSE(reader.next());
}

}  // namespace
}  // namespace undulate::io
