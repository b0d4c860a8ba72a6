#include "undulate/kinematics/analysis.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

struct Case {
  double sigma;
  double noise;
  double sigma_tolerance;
  double xi_tolerance;
};

void PrintTo(const Case& c, std::ostream* out) {
  *out << "sigma " << c.sigma << ", noise " << c.noise << " BL";
}

class SyntheticRecovery : public ::testing::TestWithParam<Case> {};

// Issue targets: 21 points, 300 frames; 1 % noise: σ ± 0.03, ξ ± 0.02; 2 %: σ ± 0.05, ξ ± 0.03.
// Each trial also has 3 % likelihood dropouts, y-down pixel coordinates and its own ξ and tilt.
TEST_P(SyntheticRecovery, RecoversXiSigmaFrequencyAndDirection) {
  const Case c = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SyntheticTrial spec;
    spec.sigma = c.sigma;
    spec.noise = c.noise;
    spec.dropout = 0.03;
    spec.seed = seed;
    spec.xi = 0.55 + 0.2 * seed;
    spec.orientation_deg = 25.0 * seed;
    spec.head_to_tail = seed != 2;
    TrialConfig config;
    config.fps = spec.fps;
    const TrialAnalysis a = analyze_tracks(make_synthetic_trial(spec), config);
    EXPECT_NEAR(a.loop.sigma, c.sigma, c.sigma_tolerance) << "seed " << seed;
    EXPECT_NEAR(a.xi, spec.xi, c.xi_tolerance) << "seed " << seed;
    EXPECT_NEAR(a.frequency_hz, spec.frequency_hz, 0.02) << "seed " << seed;
    EXPECT_NEAR(a.loop.sigma_variance_ratio, a.loop.sigma * a.loop.sigma, 1e-12);
    if (c.sigma > 0.2) {
      EXPECT_EQ(a.loop.head_to_tail, spec.head_to_tail) << "seed " << seed;
    }
    EXPECT_NEAR(a.speed_bl_per_cycle, spec.speed_bl_per_cycle, 0.05) << "seed " << seed;
    EXPECT_GT(a.frames_used, 280);
  }
}

INSTANTIATE_TEST_SUITE_P(Waves, SyntheticRecovery,
                         ::testing::Values(Case{0.0, 0.01, 0.03, 0.02}, Case{0.5, 0.01, 0.03, 0.02},
                                           Case{1.0, 0.01, 0.03, 0.02}, Case{0.0, 0.02, 0.05, 0.03},
                                           Case{0.5, 0.02, 0.05, 0.03},
                                           Case{1.0, 0.02, 0.05, 0.03}));

TEST(Analysis, NoiseCorrectionIsWhatMakesAStandingWaveReadStanding) {
  SyntheticTrial spec;
  spec.sigma = 0.0;
  spec.noise = 0.02;
  TrialConfig config;
  config.fps = spec.fps;
  const TrialAnalysis a = analyze_tracks(make_synthetic_trial(spec), config);
  EXPECT_GT(a.loop.sigma_raw, 0.03);                // noise inflates the minor axis...
  EXPECT_LT(a.loop.sigma, 0.5 * a.loop.sigma_raw);  // ...and the correction removes most of it
}

TEST(Analysis, ExactDataGivesExactAnswersAndHighReconstructionR2) {
  SyntheticTrial spec;
  spec.sigma = 0.3;
  TrialConfig config;
  config.fps = spec.fps;
  const TrialAnalysis a = analyze_tracks(make_synthetic_trial(spec), config);
  EXPECT_NEAR(a.xi, spec.xi, 1e-3);
  EXPECT_NEAR(a.loop.sigma, 0.3, 2e-3);
  EXPECT_NEAR(a.loop.sigma_ellipse, 0.3, 2e-3);
  EXPECT_NEAR(a.loop.ellipse_orientation_deg, spec.orientation_deg, 0.5);
  EXPECT_GT(a.r2_projection, 0.85);
  EXPECT_NEAR(a.body_length, spec.pixels_per_bl, 0.01 * spec.pixels_per_bl);
  for (int t : {0, 100, 250}) {
    EXPECT_NEAR((a.shape.col(t) - synthetic_shape(spec, t)).norm(), 0.0, 0.02);
  }
}

TEST(Analysis, YDownFlipsTheCurvatureSignButNotTheWaveDirection) {
  SyntheticTrial spec;
  spec.sigma = 0.8;
  TrialConfig config;
  config.fps = spec.fps;
  const TrialAnalysis right = analyze_tracks(make_synthetic_trial(spec), config);
  config.y_down = false;  // wrong for this video-style file: the mirror image
  const TrialAnalysis mirrored = analyze_tracks(make_synthetic_trial(spec), config);
  EXPECT_NEAR((right.shape.col(10) - synthetic_shape(spec, 10)).norm(), 0.0, 0.02);
  EXPECT_NEAR((mirrored.shape.col(10) + synthetic_shape(spec, 10)).norm(), 0.0, 0.02);
  // A mirrored travelling wave still travels head to tail.
  EXPECT_TRUE(right.loop.head_to_tail);
  EXPECT_TRUE(mirrored.loop.head_to_tail);
}

TEST(Analysis, CurvatureMatrixInputRecoversTheWave) {
  SyntheticTrial spec;
  spec.sigma = 0.6;
  const int frames = 300, samples = 41;
  Eigen::MatrixXd kappa(frames, samples);
  for (int t = 0; t < frames; ++t) {
    const Eigen::Vector2d w = synthetic_shape(spec, t);
    for (int k = 0; k < samples; ++k) {
      const double s = static_cast<double>(k) / (samples - 1);
      kappa(t, k) =
          w.x() * std::sin(2 * M_PI * spec.xi * s) + w.y() * std::cos(2 * M_PI * spec.xi * s);
    }
  }
  TrialConfig config;
  config.fps = spec.fps;
  const TrialAnalysis a = analyze_curvature(kappa, config, "matrix");
  EXPECT_NEAR(a.xi, spec.xi, 1e-3);
  EXPECT_NEAR(a.loop.sigma, 0.6, 1e-3);
  EXPECT_NEAR(a.r2_projection, 1.0, 1e-9);
  // A curvature matrix has no positions: no length or speed rather than a made-up zero.
  EXPECT_TRUE(std::isnan(a.body_length));
  EXPECT_TRUE(std::isnan(a.speed_bl_per_s));
  EXPECT_EQ(analysis_summary(a)["speed_bl_per_s"]["value"].dump(), "null");
}

TEST(Analysis, BadInputIsAnInputError) {
  SyntheticTrial spec;
  const io::TrackSet tracks = make_synthetic_trial(spec);
  TrialConfig config;
  EXPECT_THROW(analyze_tracks(tracks, config), InputError);  // no frame rate
  config.fps = 100;
  config.midline = {"p1", "p2", "nope"};
  EXPECT_THROW(analyze_tracks(tracks, config), InputError);
  config.midline = {"p1", "p2", "p3"};
  EXPECT_THROW(analyze_tracks(tracks, config), InputError);  // fewer than 4 midline parts
  io::TrackSet empty = tracks;
  empty.likelihood.setZero();
  config.midline = {};
  EXPECT_THROW(analyze_tracks(empty, config), InputError);  // every frame unusable
}

}  // namespace
}  // namespace undulate::kinematics

namespace undulate::kinematics {
namespace {

TEST(RealData, LampreyIsAHeadToTailTravellingWaveOfPlausibleShape) {
  const std::filesystem::path file =
      std::filesystem::path(UNDULATE_SHARED_DATA) / "fishmechr_lamprey/lampreydata.csv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no ../shared/data/real";
  TrialConfig config;
  config.fps = 50.0;
  config.reading.columns.x = "mxmm";
  config.reading.columns.y = "mymm";
  const TrialAnalysis a = analyze_tracks(io::read_tracks(file.string(), config.reading), config);
  EXPECT_EQ(a.frames_used, 78);  // frames 1 and 2 are empty in the file
  EXPECT_TRUE(a.loop.head_to_tail);
  EXPECT_GT(a.loop.sigma, 0.7);  // anguilliform: nearly a pure travelling wave
  EXPECT_GT(a.wavelength, 0.5);
  EXPECT_LT(a.wavelength, 1.0);
  EXPECT_GT(a.frequency_hz, 2.0);
  EXPECT_LT(a.frequency_hz, 6.0);
  EXPECT_GT(a.body_length, 144.0);  // the data's README: 144–160 mm
  EXPECT_LT(a.body_length, 160.0);
  EXPECT_GT(a.speed_bl_per_cycle, 0.2);
}

}  // namespace
}  // namespace undulate::kinematics

namespace undulate::kinematics {
namespace {

// Every real time series in ../shared/data/real runs end to end with sensible values.
TEST(RealData, EveryTimeSeriesSampleRunsEndToEnd) {
  const std::filesystem::path real = UNDULATE_SHARED_DATA;
  if (!std::filesystem::is_directory(real)) GTEST_SKIP() << "no ../shared/data/real";
  const std::vector<std::pair<std::string, double>> samples = {
      {"fishmechr_prickleback_sleap/XMUC02_Trial1_sleap-1.csv", 60.0},
      {"deepdanio_zebrafish_larvae_dlc/01101DLC_resnet50_larvae_ERMar8shuffle1_1000000.csv",
       1000.0},
      {"deepdanio_zebrafish_larvae_dlc/01105DLC_resnet50_larvae_ERMar8shuffle1_1000000.csv",
       1000.0},
      {"deepdanio_zebrafish_larvae_dlc/01128DLC_resnet50_larvae_ERMar8shuffle1_1000000.csv",
       1000.0},
      {"sleap_formats/predictions.analysis.h5", 30.0},
  };
  for (const auto& [file, fps] : samples) {
    TrialConfig config;
    config.fps = fps;
    const TrialAnalysis a = analyze_tracks(io::read_tracks((real / file).string()), config);
    EXPECT_GT(a.frames_used, a.frames_total / 2) << file;
    EXPECT_GT(a.xi, config.wave.xi_min) << file;
    EXPECT_LT(a.xi, config.wave.xi_max) << file;
    EXPECT_GE(a.loop.sigma, 0.0) << file;
    EXPECT_LE(a.loop.sigma, 1.0) << file;
    EXPECT_GT(a.frequency_hz, 0.0) << file;
    EXPECT_LT(a.frequency_hz, fps / 2) << file;
    EXPECT_TRUE(std::isfinite(a.body_length)) << file;
  }
  // The zebrafish larvae are 3.7 mm ≈ 165–171 px (the data's README).
  TrialConfig config;
  config.fps = 1000.0;
  const TrialAnalysis fish =
      analyze_tracks(io::read_tracks((real / samples[1].first).string()), config);
  EXPECT_GT(fish.body_length, 160.0);
  EXPECT_LT(fish.body_length, 175.0);
}

}  // namespace
}  // namespace undulate::kinematics
