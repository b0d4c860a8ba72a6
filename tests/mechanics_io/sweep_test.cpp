#include "undulate/mechanics_io/sweep.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

TEST(Sweep, AxesFromRangesAndLists) {
  const SweepAxis range = parse_sweep_axis("sigma=0:1:5");
  EXPECT_EQ(range.key, "sigma");
  EXPECT_EQ(range.values, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_EQ(range.target, SweepTarget::gait_field);
  const SweepAxis list = parse_sweep_axis("limbs.length=0.05,0.17,0.30");
  EXPECT_EQ(list.values, (std::vector<double>{0.05, 0.17, 0.30}));
  EXPECT_EQ(list.target, SweepTarget::model_key);
  for (const char* bad : {"sigma", "=1,2", "sigma=", "sigma=0:1", "sigma=0:1:1", "sigma=0:1:2.5",
                          "sigma=a,b", "sigma=1,,2", "sigma=0:nan:3"}) {
    EXPECT_THROW(parse_sweep_axis(bad), InputError) << bad;
  }
}

mechanics::GaitOptions small_options() {
  mechanics::GaitOptions options;
  options.integration.steps = 40;
  options.estimate_error = false;
  options.stokes_radial = 3;
  options.stokes_angular = 16;
  return options;
}

SweepModel document_model(std::vector<std::string> overrides) {
  return SweepModel([overrides] { return open_model_document("lizard-kadwa", overrides); });
}

Sweep small_sweep(std::vector<std::string> overrides = {"body.elements=16"}) {
  return {document_model(std::move(overrides)),
          SweepGait("circle:r=4,direction=cw"),
          {parse_sweep_axis("limbs.gamma=0,0.5"), parse_sweep_axis("r=3,5")},
          small_options()};
}

TEST(Sweep, GridVariesTheLastAxisFastest) {
  Sweep sweep = small_sweep();
  sweep.axes = {parse_sweep_axis("a=1,2"), parse_sweep_axis("b=10,20,30")};
  ASSERT_EQ(sweep.size(), 6u);
  EXPECT_EQ(sweep.point(0), (std::vector<double>{1, 10}));
  EXPECT_EQ(sweep.point(2), (std::vector<double>{1, 30}));
  EXPECT_EQ(sweep.point(4), (std::vector<double>{2, 20}));
}

TEST(Sweep, TypedModelAndGaitGiveTheRowsOfTheirDocumentAndSpec) {
  // A built model and a fixed loop serve as they are, and agree with the document and SPEC.
  const mechanics::Model model = load_model("lizard-kadwa", {"body.elements=16"});
  const Sweep typed{SweepModel(model),
                    SweepGait(parse_gait("circle:r=4,direction=cw")),
                    {{"r", {4.0}, SweepTarget::gait_field}},
                    small_options()};
  EXPECT_THROW(run_sweep(typed, "", {}, {}), InputError);  // a fixed loop has no field r
  Sweep built = typed;
  built.axes = {{"limbs.gamma", {0.5}, SweepTarget::model_key}};
  EXPECT_THROW(run_sweep(built, "", {}, {}), InputError);  // a built model has no keys to set
  built.axes = {{"solver.max_iterations", {100.0}, SweepTarget::model_key}};
  built.model = document_model({"body.elements=16"});
  const SweepResult from_document = run_sweep(built, "", {}, {});
  Sweep spec = small_sweep();
  spec.axes = {{"r", {4.0}, SweepTarget::gait_field}};
  const SweepResult from_spec = run_sweep(spec, "", {}, {});
  ASSERT_EQ(from_document.rows.size(), 1u);
  ASSERT_EQ(from_spec.rows.size(), 1u);
  EXPECT_TRUE(from_spec.rows[0].ok) << from_spec.rows[0].status;
  EXPECT_EQ(from_spec.columns.front().name, "r");
  // Every cell after the axis value: the same displacement from either form.
  EXPECT_EQ(
      std::vector<std::string>(from_document.rows[0].cells.begin() + 1,
                               from_document.rows[0].cells.end()),
      std::vector<std::string>(from_spec.rows[0].cells.begin() + 1, from_spec.rows[0].cells.end()));
}

TEST(Sweep, ResumesFromItsJournalWithIdenticalRows) {
  const Sweep spec = small_sweep();
  const auto folder = std::filesystem::temp_directory_path() / "undulate_sweep_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto journal = folder / "journal";
  const auto full = run_sweep(spec, "spec", journal, {}).rows;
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
  const auto resumed = run_sweep(spec, "spec", journal, [&computed] { ++computed; }).rows;
  EXPECT_EQ(computed, 4);
  ASSERT_EQ(resumed.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) EXPECT_EQ(resumed[i].cells, full[i].cells) << i;

  // A journal of another sweep is not reused.
  Sweep other = spec;
  other.gait = SweepGait("circle:r=4");
  const auto fresh = run_sweep(other, "other spec", journal, {}).rows;
  EXPECT_NE(fresh[0].cells, full[0].cells);
  std::filesystem::remove_all(folder);
}

// A journal line edited or damaged since it was written (a result cell made nan or 1e300, an axis
// value changed) fails its digest: the point is computed again, not resumed with those numbers.
TEST(Sweep, EditedJournalLinesAreComputedAgain) {
  const Sweep spec = small_sweep();
  const auto folder = std::filesystem::temp_directory_path() / "undulate_sweep_edit_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto journal = folder / "journal";
  const auto full = run_sweep(spec, "spec", journal, {}).rows;
  std::vector<std::string> lines;
  {
    std::ifstream in(journal);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 5u);
  auto replace_cell = [](std::string line, std::size_t cell, const std::string& text) {
    std::size_t begin = 0;
    for (std::size_t k = 0; k < cell; ++k) begin = line.find('\t', begin) + 1;
    const std::size_t end = line.find('\t', begin);
    return line.replace(begin, end - begin, text);
  };
  {
    std::ofstream out(journal, std::ios::trunc);
    out << lines[0] << '\n'
        << replace_cell(lines[1], 4, "nan") << '\n'
        << replace_cell(lines[2], 3, "1e300") << '\n'
        << replace_cell(lines[3], 2, "0.9") << '\n'
        << lines[4] << '\n';
  }
  const auto resumed = run_sweep(spec, "spec", journal, {}).rows;
  ASSERT_EQ(resumed.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) EXPECT_EQ(resumed[i].cells, full[i].cells) << i;
  // A journal path that names some other file (a typo): refused, the file left as it was.
  const auto notes = folder / "notes.txt";
  std::ofstream(notes) << "my notes\n";
  EXPECT_THROW(run_sweep(spec, "spec", notes, {}), InputError);
  std::ifstream kept(notes);
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "my notes");
  std::filesystem::remove_all(folder);
}

TEST(Sweep, BadKeysAreTheCallersErrorButFailedSolvesAreRows) {
  Sweep spec = small_sweep();
  spec.axes = {parse_sweep_axis("limbs.gamma_typo=0,0.5")};
  EXPECT_THROW(run_sweep(spec, "", {}, {}), InputError);
  spec = small_sweep({"body.elements=16", "solver.max_iterations=1"});
  const auto rows = run_sweep(spec, "", {}, {}).rows;
  for (const auto& row : rows) {
    EXPECT_FALSE(row.ok);
    EXPECT_NE(row.status.find("did not converge"), std::string::npos) << row.status;
    EXPECT_EQ(row.cells[2], "nan");
  }
}

}  // namespace
}  // namespace undulate::mechanics_io
