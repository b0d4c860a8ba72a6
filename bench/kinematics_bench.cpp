// The kinematics target (docs/performance.md): 10,000 frames × 21 points through the whole
// `undulate analyze` pipeline, parsing a DeepLabCut CSV included.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/analysis.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

void analyze_10000_frames(benchmark::State& state) {
  SyntheticTrial spec;
  spec.frames = 10000;
  spec.noise = 0.01;
  spec.dropout = 0.02;
  const std::string path =
      (std::filesystem::temp_directory_path() / "undulate-bench-10000.csv").string();
  io::write_deeplabcut_csv(path, make_synthetic_trial(spec));
  TrialConfig config;
  config.fps = spec.fps;
  for (auto _ : state) {
    const TrialAnalysis a = analyze_tracks(io::read_tracks(path), config);
    benchmark::DoNotOptimize(a.loop.sigma);
  }
  std::filesystem::remove(path);
}
BENCHMARK(analyze_10000_frames)->Unit(benchmark::kMillisecond)->UseRealTime();

void parse_10000_frames(benchmark::State& state) {
  SyntheticTrial spec;
  spec.frames = 10000;
  const std::string path =
      (std::filesystem::temp_directory_path() / "undulate-bench-parse.csv").string();
  io::write_deeplabcut_csv(path, make_synthetic_trial(spec));
  for (auto _ : state) benchmark::DoNotOptimize(io::read_tracks(path).x.data());
  std::filesystem::remove(path);
}
BENCHMARK(parse_10000_frames)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace undulate::kinematics
