#include "undulate/io/tracks.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kReal = UNDULATE_SHARED_DATA;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = undulate::tests::test_folder() / ("tracks-" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& path, const TrackReadOptions& options = {}) {
  try {
    read_tracks(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Tracks, OwnFixturesOfEveryTextFormat) {
  const auto dlc = read_tracks(write_temp("dlc.csv",
                                          "scorer,s,s,s,s,s,s\nbodyparts,head,head,head,tail,tail,"
                                          "tail\ncoords,x,y,likelihood,x,y,likelihood\n"
                                          "0,1,2,0.9,3,4,0.8\n1,,,,5,6,0.7\n"));
  EXPECT_EQ(dlc.format, "deeplabcut-csv");
  EXPECT_EQ(dlc.point_names, (std::vector<std::string>{"head", "tail"}));
  EXPECT_DOUBLE_EQ(dlc.x(0, 1), 3.0);
  EXPECT_TRUE(std::isnan(dlc.x(1, 0)));
  const auto sleap =
      read_tracks(write_temp("sleap.csv",
                             "track,frame_idx,instance.score,A.x,A.y,A.score,B.x,B.y,B.score\n,0,1,"
                             "1,2,0.5,3,4,0.6\n,2,1,5,6,,7,8,0.9\n"));
  EXPECT_EQ(sleap.frame_count(), 3);  // frame 1 missing: a NaN row keeps time uniform
  EXPECT_TRUE(std::isnan(sleap.x(1, 0)));
  EXPECT_DOUBLE_EQ(sleap.likelihood(2, 0), 1.0);
  const auto long_csv =
      read_tracks(write_temp("long.csv", "frame,point,x,y\n1,a,0,0\n1,b,1,0\n2,a,0,1\n2,b,1,1\n"));
  EXPECT_EQ(long_csv.format, "long-csv");
  EXPECT_DOUBLE_EQ(long_csv.y(1, 1), 1.0);
}

TEST(Tracks, MalformedInputNamesFileLineAndField) {
  EXPECT_THAT(
      error_of(write_temp("bad1.csv",
                          "scorer,s,s,s\nbodyparts,h,h,h\ncoords,x,y,likelihood\n0,1,abc,0.5\n")),
      HasSubstr(":4: h.y: expected a number, got 'abc'"));
  EXPECT_THAT(error_of(write_temp("bad2.csv", "scorer,s,s\nbodyparts,h,h\ncoords,x,q\n0,1,2\n")),
              HasSubstr(":3: column 3: unknown coordinate 'q'"));
  EXPECT_THAT(error_of(write_temp("bad3.csv", "time,value\n1,2\n")),
              HasSubstr(":1: unrecognised header"));
  EXPECT_THAT(error_of(write_temp("bad4.csv",
                                  "scorer,s,s,s\nbodyparts,h,h,h\ncoords,x,y,likelihood\n0,1,2\n")),
              HasSubstr(":4: expected 4 fields"));
  EXPECT_THAT(error_of("/nonexistent/tracks.csv"), HasSubstr("cannot open"));
  const auto t = read_tracks(write_temp("ok.csv", "frame,point,x,y\n1,a,0,0\n"));
  try {
    t.point("nose");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no body part 'nose' (the file has: a)"));
  }
}

TEST(Tracks, CurvatureMatrixDetection) {
  const auto path = write_temp("kappa.csv", "1,2,3,4\n0.5,0.1,-0.2,0.3\n");
  EXPECT_TRUE(looks_like_curvature_matrix(path));
  EXPECT_EQ(read_curvature_matrix(path).rows(), 2);
  EXPECT_FALSE(looks_like_curvature_matrix(write_temp("nk.csv", "frame,point,x,y\n")));
}

class RealData : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(kReal)) GTEST_SKIP() << "no ../shared/data/real";
  }
};

TEST_F(RealData, DeepLabCutSingleMultiAnd3D) {
  const auto zebrafish = read_tracks(
      (kReal / "deepdanio_zebrafish_larvae_dlc/01101DLC_resnet50_larvae_ERMar8shuffle1_1000000.csv")
          .string());
  EXPECT_EQ(zebrafish.frame_count(), 149);
  EXPECT_EQ(zebrafish.point_names.front(), "TS");
  EXPECT_EQ(zebrafish.point_names.back(), "T4");
  const auto multi =
      (kReal / "dlc_formats/m3v1mp4shortDLC_effnet_b0_multi_mouseApr12shuffle1_5_el_filtered.csv")
          .string();
  EXPECT_EQ(read_tracks(multi).point_names.size(), 3u);
  TrackReadOptions second;
  second.individual = "individual2";
  EXPECT_EQ(read_tracks(multi, second).point_count(), 3);
  second.individual = "individual9";
  EXPECT_THAT(error_of(multi, second), HasSubstr("no such individual"));
  TrackReadOptions plane;
  plane.plane = "xz";
  EXPECT_EQ(read_tracks((kReal / "dlc_formats/vid1_DLC_3D.csv").string(), plane).point_count(), 4);
  const auto labels = read_tracks((kReal / "dlc_formats/CollectedData_Pranav.csv").string());
  EXPECT_EQ(labels.point_names.size(), 4u);
}

TEST_F(RealData, DeepLabCutH5FixedReadsAndTableFormatIsRefusedClearly) {
  const auto lizard = read_tracks(
      (kReal / "dlc3_lizard_h5/DLC_Resnet50_20_videos_0603Oct10shuffle1_snapshot_200.h5").string());
  EXPECT_EQ(lizard.frame_count(), 358);
  EXPECT_EQ(lizard.point_names,
            (std::vector<std::string>{"head", "spine1", "spine2", "tail", "feet1", "feet2"}));
  EXPECT_THAT(
      error_of((kReal / "dlc_formats/vid1_camera-1DLC_resnet50_TESTNov4shuffle1_10.h5").string()),
      HasSubstr("read the CSV DeepLabCut writes beside it"));
}

TEST_F(RealData, SleapAnalysisH5AndCsv) {
  const auto flies = read_tracks((kReal / "sleap_formats/predictions.analysis.h5").string());
  EXPECT_EQ(flies.frame_count(), 3000);
  EXPECT_EQ(flies.point_count(), 13);
  EXPECT_EQ(flies.point_names[0], "head");
  TrackReadOptions second;
  second.individual = "track_1";
  EXPECT_NE(read_tracks((kReal / "sleap_formats/predictions.analysis.h5").string(), second).x(0, 0),
            flies.x(0, 0));
  const auto robot = read_tracks(
      (kReal / "sleap_formats/small_robot.000_small_robot_3_frame.analysis.h5").string());
  EXPECT_EQ(robot.frame_count(), 3);
  const auto fish =
      read_tracks((kReal / "fishmechr_prickleback_sleap/XMUC02_Trial1_sleap-1.csv").string());
  EXPECT_EQ(fish.frame_count(), 711);
  EXPECT_EQ(fish.point_names.front(), "Snout");
}

TEST_F(RealData, LongCsvWithConfiguredColumns) {
  TrackReadOptions options;
  options.columns.x = "mxmm";
  options.columns.y = "mymm";
  const auto lamprey = read_tracks((kReal / "fishmechr_lamprey/lampreydata.csv").string(), options);
  EXPECT_EQ(lamprey.frame_count(), 80);
  EXPECT_EQ(lamprey.point_count(), 20);
  EXPECT_TRUE(std::isnan(lamprey.x(0, 0)));  // frames 1 and 2 are empty in the file
  EXPECT_FALSE(std::isnan(lamprey.x(2, 0)));
}

}  // namespace
}  // namespace undulate::io
