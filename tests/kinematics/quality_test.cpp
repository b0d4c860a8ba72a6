// Quality warnings, non-finite results and progress of the body-wave analysis (issue #13):
// results the data cannot carry are flagged, in `warnings` and a `quality` verdict.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/analysis.hpp"
#include "undulate/kinematics/report.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

TrialConfig config_for(const SyntheticTrial& spec) {
  TrialConfig config;
  config.fps = spec.fps;
  return config;
}

bool any_warning(const TrialAnalysis& a, const std::string& text) {
  for (const auto& w : a.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

SyntheticTrial noisy_trial() {
  SyntheticTrial spec;
  spec.xi = 0.65;
  spec.noise = 0.005;
  spec.dropout = 0.02;
  return spec;
}

TEST(Quality, CleanTrialIsGoodAndBothFrequenciesAgree) {
  const SyntheticTrial spec = noisy_trial();
  const TrialAnalysis a = analyze_tracks(make_synthetic_trial(spec), config_for(spec));
  EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
  EXPECT_EQ(a.quality, "good");
  EXPECT_NEAR(a.tail_frequency_hz, spec.frequency_hz, 0.1);
  EXPECT_EQ(a.longest_usable_run, spec.frames);
  EXPECT_EQ(analysis_summary(a)["quality"], "good");
}

TEST(Quality, TrackingGlitchesAreRejectedBeforeTheyMoveXiOrSigma) {
  // A tracker's glitch: a point, with full likelihood, far from the body for a frame or two.
  const SyntheticTrial spec = noisy_trial();
  const io::TrackSet clean = make_synthetic_trial(spec);
  io::TrackSet glitched = clean;
  int glitches = 0;  // those not already dropped (the trial's own dropouts, under the cut-off)
  auto glitch = [&](int frame, int point, double dx, double dy) {
    glitched.x(frame, point) += dx;
    glitched.y(frame, point) += dy;
    glitches += glitched.likelihood(frame, point) >= TrialConfig{}.pcutoff ? 1 : 0;
  };
  for (int t = 20; t + 2 < glitched.frame_count(); t += 40) {
    glitch(t, 8, 1e5, 0.0);       // one frame, mid-body
    glitch(t + 1, 3, 0.0, 4000);  // two frames, near the head
    glitch(t + 2, 3, 0.0, 4000);
  }
  glitch(0, 5, 0.0, -4000);  // two frames at the start
  glitch(1, 5, 0.0, -4000);
  const int last = glitched.frame_count() - 1;
  glitch(last - 1, 15, 3000, 0.0);  // and at the end
  glitch(last, 15, 3000, 0.0);
  const TrialAnalysis reference = analyze_tracks(clean, config_for(spec));
  const TrialAnalysis a = analyze_tracks(glitched, config_for(spec));
  EXPECT_EQ(reference.points_rejected, 0);
  EXPECT_EQ(a.points_rejected, glitches);
  EXPECT_NEAR(a.xi, reference.xi, 2e-3);
  EXPECT_NEAR(a.loop.sigma, reference.loop.sigma, 2e-3);
  EXPECT_EQ(a.quality, "good");
  EXPECT_EQ(analysis_summary(a)["points_rejected"], glitches);
  // Without the rejection the same glitches move ξ and σ (this test can fail).
  TrialConfig unfiltered = config_for(spec);
  unfiltered.outlier_window = 0;
  const TrialAnalysis raw = analyze_tracks(glitched, unfiltered);
  EXPECT_GT(std::abs(raw.xi - reference.xi) + std::abs(raw.loop.sigma - reference.loop.sigma),
            0.05);
}

TEST(Quality, XiAtEitherEndOfItsSearchRange) {
  const SyntheticTrial spec = noisy_trial();  // ξ = 0.65
  TrialConfig above = config_for(spec);
  above.wave.xi_min = 1.0;
  const TrialAnalysis low = analyze_tracks(make_synthetic_trial(spec), above);
  EXPECT_TRUE(any_warning(low, "is at the lower end of its search range [1, 2.5]"));
  EXPECT_NE(low.quality, "good");
  TrialConfig below = config_for(spec);
  below.wave.xi_max = 0.4;
  const TrialAnalysis high = analyze_tracks(make_synthetic_trial(spec), below);
  EXPECT_TRUE(any_warning(high, "upper end of its search range [0.2, 0.4]"));
}

TEST(Quality, TooFewContiguousFramesPerCycle) {
  const SyntheticTrial spec = noisy_trial();  // 75 frames per cycle
  io::TrackSet tracks = make_synthetic_trial(spec);
  for (int t = 0; t < tracks.frame_count(); ++t) {
    if (t % 30 >= 20) tracks.likelihood.row(t).setZero();  // 10-frame gaps, beyond max_gap 5
  }
  const TrialAnalysis a = analyze_tracks(tracks, config_for(spec));
  EXPECT_EQ(a.longest_usable_run, 20);
  EXPECT_TRUE(any_warning(a,
                          "too few contiguous frames per cycle: the longest run of usable "
                          "frames is 20 for a cycle of 75"));
  EXPECT_NE(a.quality, "good");
}

TEST(Quality, BodyWaveAndTailFrequenciesDisagree) {
  const SyntheticTrial spec = noisy_trial();  // 2 Hz
  io::TrackSet tracks = make_synthetic_trial(spec);
  // The tail marker flicks sideways at 20 Hz, far more than the body wave moves it.
  const int tail = tracks.point_count() - 1;
  for (int t = 0; t < tracks.frame_count(); ++t) {
    tracks.y(t, tail) += 600.0 * std::sin(2 * M_PI * 20.0 * t / spec.fps);
  }
  // A flick this large and fast reads as glitches to the outlier rejection, which would drop most
  // of it: off here, so that the warning itself is tested.
  TrialConfig config = config_for(spec);
  config.outlier_window = 0;
  const TrialAnalysis a = analyze_tracks(tracks, config);
  EXPECT_EQ(a.points_rejected, 0);
  EXPECT_NEAR(a.frequency_hz, 2.0, 0.2);
  EXPECT_NEAR(a.tail_frequency_hz, 20.0, 0.5);
  EXPECT_TRUE(any_warning(a, "frequency estimates disagree: the body wave gives 2"));
  EXPECT_TRUE(any_warning(a, "the lateral excursion of the last marker (p21) 20"));
}

TEST(Quality, LowRSquaredOnAShapelessBody) {
  // κ(s, t) that is no wave at all: independent values at every s and t.
  Eigen::MatrixXd kappa(200, 21);
  std::uint32_t state = 12345;
  for (Eigen::Index i = 0; i < kappa.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    kappa(i) = static_cast<double>(state >> 8) / 16777216.0 - 0.5;
  }
  TrialConfig config;
  config.fps = 30;
  const TrialAnalysis a = analyze_curvature(kappa, config, "noise.csv");
  EXPECT_TRUE(any_warning(a, "low R^2")) << a.r2_projection;
  EXPECT_EQ(a.quality, "unreliable");
}

TEST(Quality, OverflowingCurvatureIsAComputationErrorNamingTheValue) {
  Eigen::MatrixXd kappa(40, 21);
  for (int t = 0; t < 40; ++t) {
    for (int k = 0; k < 21; ++k) kappa(t, k) = std::sin(2 * M_PI * (t / 10.0 + 0.7 * k / 20.0));
  }
  kappa.row(5).setConstant(1e308);
  TrialConfig config;
  config.fps = 30;
  try {
    analyze_curvature(kappa, config, "kappa.csv");
    FAIL() << "an overflowing curvature matrix was accepted";
  } catch (const ComputationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("kappa.csv: "));
    EXPECT_THAT(e.what(), testing::AnyOf(HasSubstr(" is nan"), HasSubstr(" is inf")));
  }
}

// A trial's results do not depend on its unit up to the largest coordinate analysed (1e100), and
// one coordinate beyond it, or a frame whose length overflows, is refused naming frame and part
// (an overflowing length had made the arc positions NaN and aborted the curvature spline).
TEST(Quality, HugeCoordinatesGiveTheSameWaveOrAreRefusedByName) {
  const SyntheticTrial spec = noisy_trial();
  const io::TrackSet tracks = make_synthetic_trial(spec);
  const TrialAnalysis reference = analyze_tracks(tracks, config_for(spec));
  // Its largest coordinate half the bound (dropped points are NaN).
  double largest = 0.0;
  for (const Eigen::MatrixXd* m : {&tracks.x, &tracks.y}) {
    largest = std::max(largest, m->array().isFinite().select(m->array().abs(), 0.0).maxCoeff());
  }
  const double scale = 0.5 * kMaxCoordinate / largest;
  io::TrackSet scaled = tracks;
  scaled.x *= scale;
  scaled.y *= scale;
  const TrialAnalysis large = analyze_tracks(scaled, config_for(spec));
  EXPECT_NEAR(large.xi, reference.xi, 1e-9 * reference.xi);
  EXPECT_NEAR(large.loop.sigma, reference.loop.sigma, 1e-6);
  EXPECT_NEAR(large.body_length, scale * reference.body_length, 1e-9 * large.body_length);
  EXPECT_EQ(large.quality, reference.quality);
  for (const double glitch : {1e101, -1e200, 1e308}) {
    io::TrackSet bad = tracks;
    bad.y(40, 3) = glitch;
    bad.likelihood(40, 3) = 1.0;  // not a dropout, which would be a missing point
    try {
      analyze_tracks(bad, config_for(spec));
      FAIL() << glitch << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(": frame " + std::to_string(bad.frames[40]) + ": " +
                                      bad.point_names[3] + ".y = "));
    }
  }
}

// Three body parts tracked at one place in every frame give two chords of no length and two
// curvature knots at one arc position: a ComputationError naming the frame (it had aborted).
TEST(Quality, CoincidentBodyPartsAreAComputationErrorNamingTheFrame) {
  const SyntheticTrial spec = noisy_trial();
  io::TrackSet tracks = make_synthetic_trial(spec);
  for (const int p : {4, 6}) {
    tracks.x.col(p) = tracks.x.col(5);
    tracks.y.col(p) = tracks.y.col(5);
    tracks.likelihood.col(p) = tracks.likelihood.col(5);
  }
  try {
    analyze_tracks(tracks, config_for(spec));
    FAIL() << "coincident body parts were accepted";
  } catch (const ComputationError& e) {
    EXPECT_THAT(e.what(), HasSubstr(tracks.source + ": frame "));
    EXPECT_THAT(e.what(), HasSubstr("strictly increasing knots"));
  }
}

TEST(Quality, ProgressCountsTheFrameFits) {
  const SyntheticTrial spec = noisy_trial();
  std::size_t total = 0;
  std::atomic<std::size_t> done{0};
  FitProgress progress;
  progress.start = [&total](std::size_t n) { total = n; };
  progress.advance = [&done](std::size_t n) { done += n; };
  analyze_tracks(make_synthetic_trial(spec), config_for(spec), progress);
  EXPECT_GT(total, 0u);
  EXPECT_LE(done.load(), total);
  EXPECT_GT(done.load(), total * 9 / 10);
}

TEST(Quality, NamesTheConfigKeyForAPartTheDataLack) {
  const io::TrackSet tracks = make_synthetic_trial(noisy_trial());
  TrialConfig config;
  config.midline = {"p1", "nose", "p21"};
  config.origin["body.midline"] = "trial.toml:2: body.midline";
  try {
    check_track_names(tracks, config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("trial.toml:2: body.midline: no body part 'nose' in"));
  }
  config.midline.clear();
  config.feet.hind_right = "HR";
  config.origin["feet.hind_right"] = "override feet.hind_right=\"HR\"";
  try {
    check_track_names(tracks, config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("override feet.hind_right=\"HR\": no body part 'HR'"));
  }
}

// The real, gappy six-marker fish: the prickleback's Snout … BP5 at a likelihood cut-off of
// 0.8 leaves runs of at most a few frames. Its numbers are not to be trusted, and now say so.
TEST(Quality, RealGappySixMarkerFishIsFlagged) {
  const fs::path file =
      fs::path(UNDULATE_SHARED_DATA) / "fishmechr_prickleback_sleap/XMUC02_Trial1_sleap-1.csv";
  if (!fs::exists(file)) GTEST_SKIP() << "no ../shared/data/real";
  TrialConfig config;
  config.fps = 60;
  config.pcutoff = 0.8;
  config.midline = {"Snout", "BP1", "BP2", "BP3", "BP4", "BP5"};
  const TrialReport report = run_trial(file.string(), config);
  const TrialAnalysis& a = report.wave;
  EXPECT_EQ(a.quality, "unreliable");
  EXPECT_TRUE(any_warning(a, "too few contiguous frames per cycle"));
  EXPECT_GE(a.warnings.size(), 2u);
  // The same fish with all eight markers at the default cut-off is a good trial.
  config.pcutoff = 0.6;
  config.midline.clear();
  EXPECT_EQ(run_trial(file.string(), config).wave.quality, "good");
}

}  // namespace
}  // namespace undulate::kinematics
