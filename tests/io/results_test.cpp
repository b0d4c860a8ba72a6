#include "undulate/io/results.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace undulate::io
