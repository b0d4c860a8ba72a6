#include "undulate/kinematics/batch.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../io/test_folder.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path folder() {
  const fs::path f = undulate::tests::test_folder() / "batch";
  fs::create_directories(f);
  return f;
}

// Writes a synthetic trial with flatness sigma and returns its file name.
std::string trial(double sigma, unsigned seed) {
  SyntheticTrial spec;
  spec.sigma = sigma;
  spec.noise = 0.01;
  spec.seed = seed;
  const std::string name = "trial_" + std::to_string(seed) + ".csv";
  io::write_deeplabcut_csv((folder() / name).string(), make_synthetic_trial(spec));
  return name;
}

TEST(Batch, TablesGroupTestsAndACorruptTrialThatDoesNotStopTheBatch) {
  std::ofstream((folder() / "corrupt.csv").string()) << "time,value\n1,2\n";
  {
    std::ofstream m((folder() / "manifest.csv").string());
    m << "path,fps,substrate,speed\n";
    for (unsigned s = 1; s <= 3; ++s) m << trial(0.2, s) << ",150,sand," << s << "\n";
    for (unsigned s = 4; s <= 6; ++s) m << trial(0.8, s) << ",150,aerated," << s << "\n";
    m << "corrupt.csv,150,sand,9\n";
  }
  const Manifest manifest = read_manifest((folder() / "manifest.csv").string());
  ASSERT_EQ(manifest.trials.size(), 7u);
  EXPECT_EQ(manifest.group_columns, (std::vector<std::string>{"substrate", "speed"}));
  const auto rows = run_batch(manifest, {});
  EXPECT_FALSE(rows[6].ok);
  EXPECT_THAT(rows[6].error, HasSubstr("unrecognised header"));
  for (int i = 0; i < 6; ++i)
    EXPECT_TRUE(rows[static_cast<std::size_t>(i)].ok) << rows[static_cast<std::size_t>(i)].error;
  const auto comparisons = compare_groups(manifest, rows, "sigma", "substrate");
  ASSERT_EQ(comparisons.size(), 1u);
  EXPECT_EQ(comparisons[0].a.n, 3);  // the corrupt trial is left out
  EXPECT_LT(comparisons[0].student.p, 1e-4);
  EXPECT_LT(comparisons[0].welch.p, 1e-3);
  EXPECT_NEAR(comparisons[0].a.mean, 0.8, 0.03);  // "aerated" sorts first
  // One trial a group: no test, and nothing of it reads as a number.
  for (const GroupComparison& single : compare_groups(manifest, rows, "sigma", "speed")) {
    EXPECT_EQ(single.a.n, 1);
    for (const stats::TestResult& test : {single.student, single.welch}) {
      EXPECT_TRUE(std::isnan(test.statistic) && std::isnan(test.df) && std::isnan(test.p));
    }
  }
  const auto summaries = group_summaries(manifest, rows);
  EXPECT_FALSE(summaries.empty());
  const stats::Correlation c = correlate(manifest, rows, "speed", "sigma");
  EXPECT_EQ(c.n, 6);
  EXPECT_GT(c.rho, 0.8);
  EXPECT_THROW(correlate(manifest, rows, "nonsense", "sigma"), InputError);
}

TEST(Batch, BadManifestsNameTheLineAndColumn) {
  auto error_of = [](const std::string& text) {
    const auto p = (folder() / "bad_manifest.csv").string();
    std::ofstream(p) << text;
    try {
      read_manifest(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("file,fps\na.csv,100\n"), HasSubstr(":1: missing column 'path'"));
  EXPECT_THAT(error_of("path,fps\na.csv,fast\n"),
              HasSubstr(":2: column 'fps': expected a finite number"));
  EXPECT_THAT(error_of("path,fps\na.csv,0\n"), HasSubstr(":2: column 'fps': must be > 0"));
  EXPECT_THAT(error_of("path,group\n,x\n"), HasSubstr(":2: column 'path': empty"));
  EXPECT_THAT(error_of("path,group\na.csv\n"), HasSubstr(":2: expected 2 fields"));
  EXPECT_THAT(error_of("path\n"), HasSubstr("lists no trials"));
}

}  // namespace
}  // namespace undulate::kinematics
