// The kinematics target (docs/performance.md): 10,000 frames × 21 points through the whole
// `undulate analyze` pipeline, parsing a DeepLabCut CSV included, and its stages one by one
// (scripts/timing.sh analyze times the whole process against numpy.loadtxt).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <numeric>

#include "undulate/io/results.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/analysis.hpp"
#include "undulate/kinematics/clean.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

SyntheticTrial bench_trial() {
  SyntheticTrial spec;
  spec.frames = 10000;
  spec.noise = 0.01;
  spec.dropout = 0.02;
  return spec;
}

// The bench trial written once as a DeepLabCut CSV (removed at exit).
const std::string& bench_csv() {
  static const struct File {
    std::string path =
        (std::filesystem::temp_directory_path() / "undulate-bench-10000.csv").string();
    File() { io::write_deeplabcut_csv(path, make_synthetic_trial(bench_trial())); }
    ~File() { std::filesystem::remove(path); }
  } file;
  return file.path;
}

TrialConfig bench_config() {
  TrialConfig config;
  config.fps = bench_trial().fps;
  return config;
}

std::vector<int> all_columns(const io::TrackSet& tracks) {
  std::vector<int> columns(static_cast<std::size_t>(tracks.point_count()));
  std::iota(columns.begin(), columns.end(), 0);
  return columns;
}

// The position fits' input: each usable frame's markers at their own chord-length s.
std::vector<FramePoints> bench_frames() {
  const io::TrackSet tracks = io::read_tracks(bench_csv());
  const TrialConfig config = bench_config();
  const CleanTracks clean =
      clean_tracks(tracks, all_columns(tracks), config.pcutoff, config.max_gap, config.y_down);
  std::vector<FramePoints> frames;
  for (int t = 0; t < tracks.frame_count(); ++t) {
    if (!clean.usable[static_cast<std::size_t>(t)] || !clean.x.row(t).allFinite()) continue;
    Eigen::Matrix2Xd points(2, clean.x.cols());
    points.row(0) = clean.x.row(t);
    points.row(1) = clean.y.row(t);
    const Midline m = make_midline(points);
    frames.push_back({m.points, m.s, chord_angles(m)});
  }
  return frames;
}

void analyze_10000_frames(benchmark::State& state) {
  const std::string& path = bench_csv();  // written before the clock starts
  const TrialConfig config = bench_config();
  for (auto _ : state) {
    const TrialAnalysis a = analyze_tracks(io::read_tracks(path), config);
    benchmark::DoNotOptimize(a.loop.sigma);
  }
}
BENCHMARK(analyze_10000_frames)->Unit(benchmark::kMillisecond)->UseRealTime();

// Stages of the pipeline, each on the same 10,000 frames.
void stage_parse(benchmark::State& state) {
  const std::string& path = bench_csv();
  for (auto _ : state) benchmark::DoNotOptimize(io::read_tracks(path).x.data());
}
BENCHMARK(stage_parse)->Unit(benchmark::kMillisecond)->UseRealTime();

void stage_clean(benchmark::State& state) {
  const io::TrackSet tracks = io::read_tracks(bench_csv());
  const TrialConfig config = bench_config();
  const std::vector<int> columns = all_columns(tracks);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        clean_tracks(tracks, columns, config.pcutoff, config.max_gap, config.y_down).frames_used);
  }
}
BENCHMARK(stage_clean)->Unit(benchmark::kMillisecond)->UseRealTime();

void stage_curvature(benchmark::State& state) {
  const std::vector<FramePoints> frames = bench_frames();
  const TrialConfig config = bench_config();
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(config.samples, 0.0, 1.0);
  for (auto _ : state) {
    for (const auto& f : frames) {
      const Midline m{f.points, f.s, 1.0};
      benchmark::DoNotOptimize(midline_curvature(m, grid, config.curvature).data());
    }
  }
}
BENCHMARK(stage_curvature)->Unit(benchmark::kMillisecond)->UseRealTime();

void stage_xi_search(benchmark::State& state) {
  const std::vector<FramePoints> frames = bench_frames();
  const TrialConfig config = bench_config();
  for (auto _ : state) benchmark::DoNotOptimize(fit_xi_to_points(frames, config.wave));
}
BENCHMARK(stage_xi_search)->Unit(benchmark::kMillisecond)->UseRealTime();

void stage_frame_fits(benchmark::State& state) {
  const std::vector<FramePoints> frames = bench_frames();
  for (auto _ : state) benchmark::DoNotOptimize(fit_frame_shapes(frames, 0.8).data());
}
BENCHMARK(stage_frame_fits)->Unit(benchmark::kMillisecond)->UseRealTime();

// One of analyze's κ(s, t) tables: 10,000 rows of frame, time and 41 samples.
void stage_write_curvature_csv(benchmark::State& state) {
  std::vector<io::Column> columns(43, {"kappa", "1/BL"});
  std::vector<std::vector<double>> rows;
  const Eigen::MatrixXd kappa = Eigen::MatrixXd::Random(10000, 41) * 6.0;
  for (int t = 0; t < 10000; ++t) {
    std::vector<double> row = {static_cast<double>(t), t / 150.0};
    for (Eigen::Index k = 0; k < kappa.cols(); ++k) row.push_back(kappa(t, k));
    rows.push_back(std::move(row));
  }
  const auto path = std::filesystem::temp_directory_path() / "undulate-bench-curvature.csv";
  for (auto _ : state) io::write_csv(path, columns, rows, {});
  std::filesystem::remove(path);
}
BENCHMARK(stage_write_curvature_csv)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace undulate::kinematics
