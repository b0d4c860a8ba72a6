#include "undulate/io/csv_reader.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("undulate-csv-" + name);
  std::ofstream(path) << text;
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

}  // namespace
}  // namespace undulate::io
