#include "undulate/mechanics_io/sweep.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::mechanics_io {
namespace {

TEST(Sweep, AxesFromRangesAndLists) {
  const SweepAxis range = parse_sweep_axis("sigma=0:1:5");
  EXPECT_EQ(range.key, "sigma");
  EXPECT_EQ(range.values, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_FALSE(range.is_model_key());
  const SweepAxis list = parse_sweep_axis("limbs.length=0.05,0.17,0.30");
  EXPECT_EQ(list.values, (std::vector<double>{0.05, 0.17, 0.30}));
  EXPECT_TRUE(list.is_model_key());
  for (const char* bad : {"sigma", "=1,2", "sigma=", "sigma=0:1", "sigma=0:1:1", "sigma=0:1:2.5",
                          "sigma=a,b", "sigma=1,,2", "sigma=0:nan:3"}) {
    EXPECT_THROW(parse_sweep_axis(bad), InputError) << bad;
  }
}

TEST(Sweep, GridVariesTheLastAxisFastest) {
  SweepSpec spec;
  spec.axes = {parse_sweep_axis("a=1,2"), parse_sweep_axis("b=10,20,30")};
  ASSERT_EQ(spec.size(), 6u);
  EXPECT_EQ(spec.point(0), (std::vector<double>{1, 10}));
  EXPECT_EQ(spec.point(2), (std::vector<double>{1, 30}));
  EXPECT_EQ(spec.point(4), (std::vector<double>{2, 20}));
}

SweepSpec small_spec() {
  SweepSpec spec;
  spec.model = "lizard-kadwa";
  spec.overrides = {"body.elements=16"};
  spec.gait = "circle:r=4,direction=cw";
  spec.axes = {parse_sweep_axis("limbs.gamma=0,0.5"), parse_sweep_axis("r=3,5")};
  spec.options.integration.steps = 40;
  spec.options.estimate_error = false;
  spec.options.stokes_radial = 3;
  spec.options.stokes_angular = 16;
  return spec;
}

TEST(Sweep, ResumesFromItsJournalWithIdenticalRows) {
  const SweepSpec spec = small_spec();
  const auto folder = std::filesystem::temp_directory_path() / "undulate_sweep_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto journal = folder / "journal";
  const auto full = run_sweep(spec, "spec", journal, {});
  ASSERT_EQ(full.size(), 4u);
  for (const auto& row : full) EXPECT_TRUE(row.ok) << row.status;

  // Keep the header, two finished rows and half of a third (a kill mid-write).
  std::ifstream in(journal);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  {
    std::ofstream out(journal, std::ios::trunc);
    out << lines[0] << '\n'
        << lines[1] << '\n'
        << lines[3] << '\n'
        << lines[2].substr(0, lines[2].size() / 2);
  }
  int computed = 0;
  const auto resumed = run_sweep(spec, "spec", journal, [&computed] { ++computed; });
  EXPECT_EQ(computed, 4);
  ASSERT_EQ(resumed.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) EXPECT_EQ(resumed[i].cells, full[i].cells) << i;

  // A journal of another sweep is not reused.
  SweepSpec other = spec;
  other.gait = "circle:r=4";
  const auto fresh = run_sweep(other, "other spec", journal, {});
  EXPECT_NE(fresh[0].cells, full[0].cells);
  std::filesystem::remove_all(folder);
}

TEST(Sweep, BadKeysAreTheCallersErrorButFailedSolvesAreRows) {
  SweepSpec spec = small_spec();
  spec.axes = {parse_sweep_axis("limbs.gamma_typo=0,0.5")};
  EXPECT_THROW(run_sweep(spec, "", {}, {}), InputError);
  spec = small_spec();
  spec.overrides.push_back("solver.max_iterations=1");
  const auto rows = run_sweep(spec, "", {}, {});
  for (const auto& row : rows) {
    EXPECT_FALSE(row.ok);
    EXPECT_NE(row.status.find("did not converge"), std::string::npos) << row.status;
    EXPECT_EQ(row.cells[2], "nan");
  }
}

}  // namespace
}  // namespace undulate::mechanics_io
