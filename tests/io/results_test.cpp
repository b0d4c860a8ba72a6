#include "undulate/io/results.hpp"

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"

namespace undulate::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = undulate::tests::test_folder() / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Results, CsvRecordsProvenanceUnitsAndRoundTripNumbers) {
  const auto folder = fresh_folder("csv");
  write_csv(folder / "t.csv", {{"r1", "rad"}, {"H_x", "BL/rad^2"}}, {{0.1, 1.0 / 3.0}, {-2, 1e-20}},
            {"undulate field x", {}});
  const std::string text = slurp(folder / "t.csv");
  EXPECT_NE(text.find("# command: undulate field x\n"), std::string::npos);
  EXPECT_NE(text.find("# units: r1[rad] H_x[BL/rad^2]\n"), std::string::npos);
  EXPECT_NE(text.find("r1,H_x\n0.1,0.3333333333333333\n-2,1e-20\n"), std::string::npos);
}

TEST(Results, CsvFromARowFillerMatchesTheTable) {
  const auto folder = fresh_folder("filler");
  const std::vector<Column> columns = {{"t", "s"}, {"x", "1"}, {"y", "1"}};
  std::vector<std::vector<double>> table;
  for (int r = 0; r < 600; ++r) table.push_back({r / 7.0, std::sin(r), r % 3 ? 1e-300 * r : NAN});
  write_csv(folder / "table.csv", columns, table, {"c", {}});
  write_csv(folder / "filled.csv", columns, table.size(),
            [&table](std::size_t r, std::span<double> row) {
              std::copy(table[r].begin(), table[r].end(), row.begin());
            },
            {"c", {}});
  EXPECT_EQ(slurp(folder / "filled.csv"), slurp(folder / "table.csv"));
  EXPECT_NE(slurp(folder / "filled.csv").find("\n3,"), std::string::npos);  // rows past a block
}

// Blocks of rows are formatted in parallel and written in order: a table of many blocks comes
// out row by row as written one at a time.
TEST(Results, CsvOfManyBlocksIsInRowOrder) {
  const auto folder = fresh_folder("order");
  std::string expected = "t,x\n";
  for (int r = 0; r < 10000; ++r) {
    expected += format_double(r) + "," + format_double(r / 3.0) + "\n";
  }
  write_csv(folder / "t.csv", {{"t", "s"}, {"x", "1"}}, 10000,
            [](std::size_t r, std::span<double> row) {
              row[0] = static_cast<double>(r);
              row[1] = static_cast<double>(r) / 3.0;
            },
            {"c", {}});
  const std::string text = slurp(folder / "t.csv");
  EXPECT_EQ(text.substr(text.find("t,x\n")), expected);
}

// A row that cannot be filled: the first such row's error, as when written serially, and no file.
TEST(Results, CsvFillerFailureRethrowsTheFirstRowsErrorAndWritesNothing) {
  const auto folder = fresh_folder("fails");
  const auto fill = [](std::size_t r, std::span<double> row) {
    if (r == 300 || r == 900 || r == 5000) throw ComputationError("row " + std::to_string(r));
    row[0] = static_cast<double>(r);
  };
  try {
    write_csv(folder / "t.csv", {{"t", "s"}}, 6000, fill, {"c", {}});
    ADD_FAILURE() << "no error";
  } catch (const ComputationError& error) {
    EXPECT_STREQ(error.what(), "row 300");
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder));
}

// The caller's work alongside: on the calling thread, its OpenMP regions on that thread alone,
// while the rows are formatted; the file is the same as without it.
TEST(Results, CsvAlongsideRunsOnTheCallingThreadWhileTheRowsAreWritten) {
  const auto folder = fresh_folder("alongside");
  const auto fill = [](std::size_t r, std::span<double> row) {
    row[0] = static_cast<double>(r) / 7.0;
  };
  write_csv(folder / "plain.csv", {{"t", "s"}}, 20000, fill, {"c", {}});
  const auto caller = std::this_thread::get_id();
  bool on_caller = false;
  int nested_team = 0;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(2);  // nested regions may have teams: its own must not
  write_csv(folder / "t.csv", {{"t", "s"}}, 20000, fill, {"c", {}}, [&] {
    on_caller = std::this_thread::get_id() == caller;
#pragma omp parallel
#pragma omp masked
    nested_team = omp_get_num_threads();
  });
  omp_set_max_active_levels(levels);
  EXPECT_TRUE(on_caller);
  EXPECT_EQ(nested_team, 1);
  EXPECT_EQ(slurp(folder / "t.csv"), slurp(folder / "plain.csv"));
  int team = 0;
#pragma omp parallel
#pragma omp masked
  team = omp_get_num_threads();
  EXPECT_EQ(team, omp_get_max_threads());  // the caller's own regions after it: a whole team
}

// Work alongside that fails: its error, even where a row fails too, and no file.
TEST(Results, CsvAlongsideFailureRethrowsItsErrorAndWritesNothing) {
  const auto folder = fresh_folder("alongside_fails");
  const auto fill = [](std::size_t r, std::span<double> row) {
    if (r == 0) throw ComputationError("row");
    row[0] = static_cast<double>(r);
  };
  try {
    write_csv(folder / "t.csv", {{"t", "s"}}, 60000, fill, {"c", {}},
              [] { throw InputError("alongside"); });
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "alongside");
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder));
}

TEST(Results, JsonCarriesVersionCommandAndParameters) {
  const auto folder = fresh_folder("json");
  RunInfo run{"undulate gait m", {{"body", {{"elements", 64}}}}};
  auto doc = provenance(run);
  doc["value"] = 1.5;
  write_json(folder / "r.json", doc);
  const auto parsed = nlohmann::json::parse(slurp(folder / "r.json"));
  EXPECT_EQ(parsed["command_line"], "undulate gait m");
  EXPECT_EQ(parsed["parameters"]["body"]["elements"], 64);
  EXPECT_TRUE(parsed.contains("undulate_version"));
}

TEST(AtomicFile, NothingAppearsUntilCommitAndAbandonedWritesLeaveNoFile) {
  const auto folder = fresh_folder("atomic");
  {
    AtomicFile file(folder / "out.csv");
    file.stream() << "partial";
    EXPECT_FALSE(fs::exists(folder / "out.csv"));
  }  // destroyed without commit, as when an exception unwinds
  EXPECT_TRUE(fs::is_empty(folder));
  {
    AtomicFile file(folder / "out.csv");
    file.stream() << "whole";
    file.commit();
  }
  EXPECT_EQ(slurp(folder / "out.csv"), "whole");
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(AtomicFile, MissingFolderIsAnInputError) {
  EXPECT_THROW(AtomicFile(fs::path("/nonexistent-undulate-dir/x.csv")), InputError);
}

TEST(Results, FormatDouble) {
  EXPECT_EQ(format_double(0.25), "0.25");
  EXPECT_EQ(format_double(std::nan("")), "nan");
  EXPECT_EQ(format_double(-1.0 / 0.0), "-inf");
}

// The digits come from Dragonbox, the layout is undulate's own: the text must be std::to_chars's
// shortest form, byte for byte, for every kind of double.
TEST(Results, FormatDoubleIsToCharsShortestForm) {
  const auto to_chars = [](double value) {
    char text[64];
    return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
  };
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -8.0,
                                0.1,
                                1e-5,
                                1e-4,
                                123456.0,
                                1e15,
                                1e16,
                                1e21,
                                1e22,
                                1e23,
                                9007199254740993.0,
                                123456789012345680000.0,
                                5e-324,
                                -2.2250738585072014e-308,
                                2.2250738585072009e-308,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                -0.00012393031897096437,
                                7.322942840884998e-06};
  for (int p = -330; p <= 310; ++p) {
    for (const double mantissa : {1.0, 2.5, 9.999999999999999, 1.2345678901234567}) {
      values.push_back(mantissa * std::pow(10.0, p));
    }
    values.push_back(std::ldexp(1.0, p));
  }
  std::mt19937_64 random(12);
  std::uniform_real_distribution<double> decade(-30.0, 30.0);
  for (int i = 0; i < 200000; ++i) {
    double bits_value;
    const std::uint64_t bits = random();
    std::memcpy(&bits_value, &bits, sizeof bits);
    if (std::isfinite(bits_value)) values.push_back(bits_value);
    const double value = std::pow(10.0, decade(random)) * (i % 2 == 0 ? 1.0 : -1.0);
    values.push_back(value);
    values.push_back(std::round(value));
    values.push_back(static_cast<float>(value));
    values.push_back(std::round(value * 1000.0) / 1000.0);
  }
  std::size_t mismatches = 0;
  for (const double value : values) {
    const std::string expected = to_chars(value);
    const std::string got = format_double(value);
    if (got != expected && ++mismatches <= 5) {
      ADD_FAILURE() << "format_double gives " << got << ", to_chars " << expected;
    }
  }
  EXPECT_EQ(mismatches, 0u) << "of " << values.size() << " values";
}

}  // namespace
}  // namespace undulate::io
