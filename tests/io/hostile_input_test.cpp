// Hostile but realistic inputs to the readers (issue #13): crafted HDF5 files whose indices and
// shapes do not agree, sizes taken from the input, devices, directories and encodings. Every case
// must be an InputError naming the file and the dataset or line, never a crash or a huge
// allocation. The files are generated here, not shipped.
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/config.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/io/results.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/batch.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::io {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return undulate::tests::test_folder() / ("hostile-" + name);
}

std::string write_text(const std::string& name, const std::string& text) {
  const auto path = temp(name);
  std::ofstream(path, std::ios::binary) << text;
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

// A small writer over the HDF5 C API for crafting files.
class H5Writer {
 public:
  explicit H5Writer(const fs::path& path) : path_(path.string()) {
    id_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(id_, 0);
  }
  ~H5Writer() { H5Fclose(id_); }
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void group(const std::string& name) {
    H5Gclose(H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  }

  void numbers(const std::string& name, const std::vector<hsize_t>& dims,
               const std::vector<double>& values) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    if (!values.empty()) {
      H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    }
    H5Dclose(set);
    H5Sclose(space);
  }

  void integers(const std::string& name, const std::vector<long long>& values) {
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set = H5Dcreate2(id_, name.c_str(), H5T_NATIVE_LLONG, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    if (n > 0) H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(set);
    H5Sclose(space);
  }

  // A chunked dataset whose chunks are never written: it declares `dims` and stores nothing.
  void declared_only(const std::string& name, const std::vector<hsize_t>& dims) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    std::vector<hsize_t> chunk(dims.size(), 1);
    chunk.back() = 1024;
    H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
    H5Dclose(
        H5Dcreate2(id_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT));
    H5Pclose(plist);
    H5Sclose(space);
  }

  void strings(const std::string& name, const std::vector<std::string>& values) {
    std::size_t width = 1;
    for (const auto& v : values) width = std::max(width, v.size());
    std::string packed;
    for (const auto& v : values) packed += v + std::string(width - v.size(), '\0');
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, width);
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set =
        H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (n > 0) H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data());
    H5Dclose(set);
    H5Sclose(space);
    H5Tclose(type);
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  hid_t id_;
};

// A DeepLabCut fixed-format .h5: two body parts (x, y, likelihood each), 4 frames; `edit` may
// replace any level or label before the file is written.
struct DlcLayout {
  std::vector<std::string> scorer = {"s"};
  std::vector<std::string> parts = {"head", "tail"};
  std::vector<std::string> coords = {"x", "y", "likelihood"};
  std::vector<long long> label0 = {0, 0, 0, 0, 0, 0};
  std::vector<long long> label1 = {0, 0, 0, 1, 1, 1};
  std::vector<long long> label2 = {0, 1, 2, 0, 1, 2};
  hsize_t rows = 4;
  hsize_t columns = 6;
};

std::string write_dlc_h5(const std::string& name, const DlcLayout& l) {
  const auto path = temp(name);
  {
    H5Writer w(path);
    w.group("/df_with_missing");
    std::vector<double> values(l.rows * l.columns);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i % 7) + 0.5;
    w.numbers("/df_with_missing/block0_values", {l.rows, l.columns}, values);
    w.strings("/df_with_missing/axis0_level0", l.scorer);
    w.strings("/df_with_missing/axis0_level1", l.parts);
    w.strings("/df_with_missing/axis0_level2", l.coords);
    w.integers("/df_with_missing/axis0_label0", l.label0);
    w.integers("/df_with_missing/axis0_label1", l.label1);
    w.integers("/df_with_missing/axis0_label2", l.label2);
  }
  return path.string();
}

TEST(HostileHdf5, WellFormedDeepLabCutFixedFormatReads) {
  const auto t = read_tracks(write_dlc_h5("dlc-ok.h5", {}));
  EXPECT_EQ(t.point_names, (std::vector<std::string>{"head", "tail"}));
  EXPECT_EQ(t.frame_count(), 4);
}

TEST(HostileHdf5, DeepLabCutLabelsThatDoNotIndexTheirLevels) {
  DlcLayout out_of_range;
  out_of_range.label1 = {0, 0, 0, 7, 7, 7};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-range.h5", out_of_range)),
              HasSubstr("dataset /df_with_missing/axis0_label1: column 3: label 7 is not an index "
                        "into the 2 names of axis0_level1"));
  DlcLayout negative;
  negative.label2 = {0, 1, -1, 0, 1, 2};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-negative.h5", negative)),
              HasSubstr("axis0_label2: column 2: label -1 is not an index"));
  DlcLayout empty_level;
  empty_level.parts = {};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-empty-level.h5", empty_level)),
              HasSubstr("axis0_level1: empty level"));
  DlcLayout short_labels;
  short_labels.label0 = {0, 0, 0};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-short.h5", short_labels)),
              HasSubstr("axis0_label0: 3 labels for 6 columns"));
  DlcLayout unknown_coord;
  unknown_coord.coords = {"x", "y", "q"};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-coord.h5", unknown_coord)),
              HasSubstr("unknown coordinate 'q'"));
  for (const std::string& message : {error_of(write_dlc_h5("dlc-range.h5", out_of_range)),
                                     error_of(write_dlc_h5("dlc-short.h5", short_labels))}) {
    EXPECT_THAT(message, HasSubstr(temp("dlc-").string()));
  }
}

TEST(HostileHdf5, DeepLabCutDuplicateBodyPartsAreRefused) {
  DlcLayout duplicate;
  duplicate.parts = {"head", "head"};
  EXPECT_THAT(error_of(write_dlc_h5("dlc-dup.h5", duplicate)),
              HasSubstr("body part 'head' has a second 'x' column"));
  const auto csv = write_text("dlc-dup.csv",
                              "scorer,s,s,s,s,s,s\nbodyparts,head,head,head,head,head,head\n"
                              "coords,x,y,likelihood,x,y,likelihood\n0,1,2,0.9,3,4,0.8\n");
  EXPECT_THAT(error_of(csv), HasSubstr(":2: column 5: body part 'head' has a second 'x' column"));
}

std::string write_sleap_h5(const std::string& name, hsize_t tracks, hsize_t nodes, hsize_t frames,
                           const std::vector<std::string>& node_names,
                           const std::vector<hsize_t>& score_dims = {}) {
  const auto path = temp(name);
  H5Writer w(path);
  w.numbers("tracks", {tracks, 2, nodes, frames},
            std::vector<double>(tracks * 2 * nodes * frames, 1.0));
  w.strings("node_names", node_names);
  if (!score_dims.empty()) {
    hsize_t n = 1;
    for (auto d : score_dims) n *= d;
    w.numbers("point_scores", score_dims, std::vector<double>(n, 0.9));
  }
  return path.string();
}

TEST(HostileHdf5, SleapZeroTracksAndMismatchedShapes) {
  EXPECT_EQ(read_tracks(write_sleap_h5("sleap-ok.h5", 1, 2, 5, {"a", "b"})).frame_count(), 5);
  EXPECT_THAT(error_of(write_sleap_h5("sleap-zero.h5", 0, 2, 5, {"a", "b"})),
              HasSubstr("dataset tracks: the file holds no tracks"));
  EXPECT_THAT(error_of(write_sleap_h5("sleap-nonodes.h5", 1, 0, 5, {})),
              HasSubstr("dataset tracks: no nodes"));
  EXPECT_THAT(error_of(write_sleap_h5("sleap-noframes.h5", 1, 2, 0, {"a", "b"})),
              HasSubstr("dataset tracks: no frames"));
  EXPECT_THAT(error_of(write_sleap_h5("sleap-names.h5", 1, 3, 5, {"a", "b"})),
              HasSubstr("dataset node_names: 2 names for 3 nodes"));
  EXPECT_THAT(error_of(write_sleap_h5("sleap-dupnames.h5", 1, 2, 5, {"a", "a"})),
              HasSubstr("node name 'a' appears twice"));
  EXPECT_THAT(error_of(write_sleap_h5("sleap-scores.h5", 1, 2, 5, {"a", "b"}, {1, 2, 4})),
              HasSubstr("dataset point_scores: shape (1, 2, 4) does not match tracks"));
  const auto path = temp("sleap-shape.h5");
  {
    H5Writer w(path);
    w.numbers("tracks", {2, 3}, std::vector<double>(6, 1.0));
    w.strings("node_names", {"a"});
  }
  EXPECT_THAT(error_of(path.string()), HasSubstr("tracks: expected shape (tracks, 2, nodes"));
}

TEST(HostileHdf5, SleapTrackNamesBeyondTheTracks) {
  const auto path = temp("sleap-tracknames.h5");
  {
    H5Writer w(path);
    w.numbers("tracks", {1, 2, 2, 4}, std::vector<double>(16, 1.0));
    w.strings("node_names", {"a", "b"});
    w.strings("track_names", {"track_0", "track_1"});
  }
  TrackReadOptions second;
  second.individual = "track_1";
  EXPECT_THAT(error_of(path.string(), second),
              HasSubstr("track 'track_1' is number 2 but tracks holds only 1"));
}

TEST(HostileHdf5, DeclaredSizeWithoutStoredDataIsRefusedBeforeAllocation) {
  const auto path = temp("sleap-huge.h5");
  {
    H5Writer w(path);
    w.declared_only("tracks", {1, 2, 10, 10000000});  // 2·10⁸ values, 1.6 GB: none stored
    w.strings("node_names", {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"});
  }
  EXPECT_LT(fs::file_size(path), 1u << 20);
  EXPECT_THAT(error_of(path.string()), HasSubstr("dataset tracks: declares"));
  const auto sparse = temp("sleap-sparse.h5");
  {
    H5Writer w(sparse);
    w.declared_only("tracks", {1, 2, 2, 10000000});  // 4·10⁷ values, 320 MB, none stored
    w.strings("node_names", {"a", "b"});
  }
  EXPECT_THAT(error_of(sparse.string()), HasSubstr("refusing a size the file does not justify"));
}

TEST(HostileHdf5, SleapDeclaringFarMoreFramesThanHoldData) {
  const auto path = temp("sleap-mostly-empty.h5");
  const hsize_t frames = 150000;
  std::vector<double> values(2 * 2 * frames, std::nan(""));
  for (hsize_t f = 0; f < 100; ++f) {
    for (hsize_t k = 0; k < 4; ++k) values[k * frames + f] = 1.0;
  }
  {
    H5Writer w(path);
    w.numbers("tracks", {1, 2, 2, frames}, values);
    w.strings("node_names", {"a", "b"});
  }
  EXPECT_THAT(error_of(path.string()),
              HasSubstr("dataset tracks: declares 150000 frames but only 100 hold a point"));
}

TEST(HostileResults, NonFiniteChecks) {
  EXPECT_NO_THROW(require_finite(1.0, "x"));
  try {
    require_finite(std::numeric_limits<double>::infinity(), "gait: displacement");
    FAIL();
  } catch (const ComputationError& e) {
    EXPECT_STREQ(e.what(), "gait: displacement is inf");
  }
  nlohmann::json document = {{"a", 1.0}, {"b", {{"c", {1.0, std::nan("")}}}}};
  EXPECT_EQ(first_non_finite(document), "b.c[1]");
  document["b"]["c"][1] = 2.0;
  EXPECT_EQ(first_non_finite(document), "");
}

TEST(HostileHdf5, NotATrackerFileAndGarbageAfterTheSignature) {
  const auto path = temp("other.h5");
  {
    H5Writer w(path);
    w.numbers("something", {3}, {1, 2, 3});
  }
  EXPECT_THAT(error_of(path.string()), HasSubstr("neither a SLEAP analysis file"));
  EXPECT_THAT(error_of(write_text("garbage.h5", std::string("\x89HDF\r\n\x1a\n", 8) + "garbage")),
              HasSubstr("cannot open as HDF5"));
}

TEST(HostileHdf5, ACorruptFileInABatchFailsOnlyItsRow) {
  const auto good = temp("batch-good.csv");
  write_deeplabcut_csv(good, kinematics::make_synthetic_trial({}));
  DlcLayout out_of_range;
  out_of_range.label1 = {0, 0, 0, 9, 9, 9};
  const auto bad_dlc = write_dlc_h5("batch-bad-dlc.h5", out_of_range);
  const auto no_tracks = write_sleap_h5("batch-zero.h5", 0, 2, 5, {"a", "b"});
  const auto manifest =
      write_text("batch-manifest.csv", "path,fps\n" + good.string() + ",150\n" + bad_dlc +
                                           ",150\n" + no_tracks + ",150\n");
  const auto rows = kinematics::run_batch(kinematics::read_manifest(manifest), {});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].ok) << rows[0].error;
  EXPECT_FALSE(rows[1].ok);
  EXPECT_THAT(rows[1].error, HasSubstr("batch-bad-dlc.h5: dataset /df_with_missing/axis0_label1"));
  EXPECT_FALSE(rows[2].ok);
  EXPECT_THAT(rows[2].error, HasSubstr("batch-zero.h5: dataset tracks: the file holds no tracks"));
  bool has_quality = false;
  for (const auto& [label, value] : rows[0].labels) {
    if (label == "quality") has_quality = !value.empty();
  }
  EXPECT_TRUE(has_quality);
}

TEST(HostileBounds, StrayFrameNumberNamesItsLine) {
  std::string sleap = "track,frame_idx,instance.score,A.x,A.y,A.score\n";
  for (int f = 0; f < 50; ++f) sleap += "," + std::to_string(f) + ",1,1,2,0.9\n";
  sleap += ",10000000,1,1,2,0.9\n";
  EXPECT_THAT(error_of(write_text("stray-sleap.csv", sleap)),
              HasSubstr(":52: frame 10000000: the frames would span 0 to 10000000 for only 51"));
  std::string dlc = "scorer,s,s,s\nbodyparts,h,h,h\ncoords,x,y,likelihood\n-900000000,1,2,1\n";
  for (int f = 0; f < 20; ++f) dlc += std::to_string(f) + ",1,2,1\n";
  EXPECT_THAT(error_of(write_text("stray-dlc.csv", dlc)), HasSubstr(":4: frame -900000000"));
  std::string long_csv = "frame,point,x,y\n";
  for (int f = 0; f < 100; ++f) long_csv += std::to_string(f) + ",a,0,0\n";
  long_csv += "123456789,a,0,0\n";
  EXPECT_THAT(error_of(write_text("stray-long.csv", long_csv)), HasSubstr(":102: frame 123456789"));
  EXPECT_THAT(error_of(write_text("huge-frame.csv", "frame,point,x,y\n1e300,a,0,0\n")),
              HasSubstr("not a whole number"));
  // Gaps that the data justify still read: 30 frames spread over 400.
  std::string gappy = "frame,point,x,y\n";
  for (int f = 0; f < 400; f += 13) gappy += std::to_string(f) + ",a,0,0\n";
  EXPECT_EQ(read_tracks(write_text("gappy.csv", gappy)).frame_count(), 391);
}

TEST(HostileBounds, LongCsvWhosePointColumnIsUniquePerRow) {
  std::string text = "frame,point,x,y\n";
  for (int r = 0; r < 3000; ++r) text += std::to_string(r) + ",p" + std::to_string(r) + ",0,0\n";
  EXPECT_THAT(error_of(write_text("unique-points.csv", text)),
              HasSubstr(":1: 3000 points in 3000 frames would need"));
}

TEST(HostileFiles, DevicesDirectoriesAndEncodings) {
  EXPECT_THAT(error_of("/dev/zero"), HasSubstr("/dev/zero: not a regular file"));
  EXPECT_THAT(error_of("/dev/null"), HasSubstr("/dev/null: not a regular file"));
  fs::create_directories(temp("a-folder"));
  EXPECT_THAT(error_of(temp("a-folder").string()), HasSubstr("is a directory"));
  EXPECT_THAT(error_of(write_text("utf16.csv", std::string("\xFF\xFE"
                                                           "f\0r\0",
                                                           6))),
              HasSubstr("UTF-16 encoded text; save it as UTF-8"));
  EXPECT_THAT(error_of(write_text("utf16be.csv", std::string("\xFE\xFF\0f\0r", 6))),
              HasSubstr("UTF-16"));
  const auto bom = read_tracks(write_text("bom.csv",
                                          "\xEF\xBB\xBF"
                                          "frame,point,x,y\n1,a,0,0\n2,a,1,1\n"));
  EXPECT_EQ(bom.frame_count(), 2);
  const auto bom_dlc = read_tracks(
      write_text("bom-dlc.csv",
                 "\xEF\xBB\xBFscorer,s,s,s\nbodyparts,h,h,h\ncoords,x,y,likelihood\n0,1,2,1\n"));
  EXPECT_EQ(bom_dlc.point_names, std::vector<std::string>{"h"});
  EXPECT_THROW(read_csv("/dev/zero"), InputError);
  EXPECT_THROW(ConfigDocument::from_file("/dev/zero"), InputError);
  EXPECT_THAT(
      [] {
        try {
          ConfigDocument::from_file(temp("a-folder").string());
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string("no error");
      }(),
      HasSubstr("is a directory"));
  EXPECT_FALSE(looks_like_curvature_matrix(write_dlc_h5("dlc-ok.h5", {})));
}

}  // namespace
}  // namespace undulate::io
