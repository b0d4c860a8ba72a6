#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <span>

#include <omp.h>

#include "undulate/cli/command.hpp"
#include "undulate/cli/figures.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/io/results.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/report.hpp"

namespace undulate::cli {
namespace {

void write_strides(const kinematics::Coordination& c, const std::filesystem::path& target,
                   const io::RunInfo& run) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : c.strides) {
    std::vector<std::string> row = {std::to_string(s.start_frame), std::to_string(s.end_frame),
                                    io::format_double(s.duration_s),
                                    io::format_double(s.length_bl)};
    for (double d : s.duty_factors) row.push_back(io::format_double(d));
    for (double v : {s.limb_phase_left, s.limb_phase_right, s.sigma, s.amplitude}) {
      row.push_back(io::format_double(v));
    }
    row.push_back(s.sequence);
    rows.push_back(std::move(row));
  }
  io::write_csv_text(target,
                     {{"start_frame", "1"},
                      {"end_frame", "1"},
                      {"duration_s", "s"},
                      {"length_bl", "BL"},
                      {"duty_FL", "1"},
                      {"duty_FR", "1"},
                      {"duty_HL", "1"},
                      {"duty_HR", "1"},
                      {"limb_phase_left", "stride"},
                      {"limb_phase_right", "stride"},
                      {"sigma", "1"},
                      {"amplitude", "1/BL"},
                      {"sequence", "text"}},
                     rows, run);
}

// Per-frame phases (rad), instantaneous frequencies (Hz), foot excursions (BL) and stance flags.
void write_phases(const kinematics::TrialAnalysis& a, const kinematics::Coordination& c,
                  const std::filesystem::path& target, const io::RunInfo& run) {
  std::vector<io::Column> columns = {{"frame", "1"},
                                     {"time_s", "s"},
                                     {"phase_fore_girdle", "rad"},
                                     {"phase_hind_girdle", "rad"},
                                     {"phase_w1", "rad"},
                                     {"phase_w2", "rad"},
                                     {"frequency_fore_girdle", "Hz"},
                                     {"frequency_hind_girdle", "Hz"}};
  for (const auto& limb : c.limbs) {
    if (!limb.present) continue;
    columns.push_back({"excursion_" + limb.name, "BL"});
    columns.push_back({"stance_" + limb.name, "1"});
  }
  const Eigen::VectorXd fore = kinematics::instantaneous_frequency(c.fore_girdle_phase, a.fps);
  const Eigen::VectorXd hind = kinematics::instantaneous_frequency(c.hind_girdle_phase, a.fps);
  std::vector<std::vector<double>> rows;
  for (int t = 0; t < a.frames_total; ++t) {
    std::vector<double> row = {static_cast<double>(a.frames[static_cast<std::size_t>(t)]),
                               a.time(t),
                               c.fore_girdle_phase(t),
                               c.hind_girdle_phase(t),
                               c.w1_phase(t),
                               c.w2_phase(t),
                               fore(t),
                               hind(t)};
    for (const auto& limb : c.limbs) {
      if (!limb.present) continue;
      row.push_back(limb.excursion(t));
      row.push_back(limb.stance[static_cast<std::size_t>(t)] ? 1.0 : 0.0);
    }
    rows.push_back(std::move(row));
  }
  io::write_csv(target, columns, rows, run);
}

void write_analysis(const kinematics::TrialReport& report, const std::filesystem::path& out,
                    const io::RunInfo& run) {
  const kinematics::TrialAnalysis& a = report.wave;
  const auto frames = static_cast<std::size_t>(a.frames_total);
  io::write_csv(
      out / "shape.csv",
      {{"frame", "1"},
       {"time_s", "s"},
       {"w1", "1/BL"},
       {"w2", "1/BL"},
       {"usable", "1"},
       {"w1_ellipse", "1/BL"},
       {"w2_ellipse", "1/BL"}},
      frames,
      [&a](std::size_t t, std::span<double> row) {
        const auto i = static_cast<Eigen::Index>(t);
        const double values[] = {static_cast<double>(a.frames[t]),
                                 a.time(i),
                                 a.shape(0, i),
                                 a.shape(1, i),
                                 a.usable[t] ? 1.0 : 0.0,
                                 a.loop.ellipse_trajectory(0, i),
                                 a.loop.ellipse_trajectory(1, i)};
        std::copy(std::begin(values), std::end(values), row.begin());
      },
      run);
  std::vector<io::Column> columns = {{"frame", "1"}, {"time_s", "s"}};
  for (Eigen::Index k = 0; k < a.s_grid.size(); ++k) {
    char label[32];
    std::snprintf(label, sizeof label, "kappa_s%.4f", a.s_grid(k));
    columns.push_back({label, "1/BL"});
  }
  // Frame, time, then the matrix's row.
  const auto matrix_rows = [&a](const Eigen::MatrixXd& m) {
    return [&a, &m](std::size_t t, std::span<double> row) {
      const auto i = static_cast<Eigen::Index>(t);
      row[0] = static_cast<double>(a.frames[t]);
      row[1] = a.time(i);
      for (Eigen::Index k = 0; k < m.cols(); ++k) row[static_cast<std::size_t>(k) + 2] = m(i, k);
    };
  };
  io::write_csv(out / "curvature.csv", columns, frames, matrix_rows(a.curvature), run);
  io::write_csv(out / "curvature_reconstructed.csv", columns, frames,
                matrix_rows(a.curvature_ellipse), run);
  if (report.coordination) {
    write_strides(*report.coordination, out / "strides.csv", run);
    write_phases(a, *report.coordination, out / "phases.csv", run);
  }
  nlohmann::json summary = io::provenance(run);
  summary.update(kinematics::report_summary(report));
  summary["files"] = {{"shape.csv", "frame, time_s, w1, w2 (1/BL), usable"},
                      {"curvature.csv", "kappa(s, t) measured, 1/BL, columns at s"},
                      {"curvature_reconstructed.csv", "kappa from the fitted ellipse, 1/BL"}};
  io::write_json(out / "summary.json", summary);
}

}  // namespace

Command analyze_command() {
  return {
      "analyze", "body wave from tracked points: curvature, xi, (w1, w2), flatness sigma",
      [](CLI::App& app, const GlobalOptions& global) {
        struct Arguments {
          std::string tracks;
          std::string config;
          std::vector<std::string> overrides;
          std::optional<double> fps;
          std::optional<double> pcutoff;
          std::string individual;
          std::string out = "results/analyze";
          bool figures = false;
        };
        auto args = std::make_shared<Arguments>();
        app.add_option("TRACKS", args->tracks,
                       "DeepLabCut CSV/.h5, SLEAP analysis .h5/CSV, long CSV, or a curvature "
                       "matrix CSV")
            ->required();
        app.add_option("--config", args->config, "trial TOML (docs/kinematics.md)");
        app.add_option("--set", args->overrides,
                       "override a trial value, e.g. --set tracks.max_gap=3")
            ->allow_extra_args(false);
        app.add_option("--fps", args->fps, "frame rate in Hz (overrides tracks.fps)");
        app.add_option("--pcutoff", args->pcutoff, "likelihood cut-off (overrides tracks.pcutoff)");
        app.add_option("--individual", args->individual, "animal/track in multi-animal files");
        app.add_option("--out", args->out, "output folder")->capture_default_str();
        app.add_flag("--figures", args->figures, "draw kappa(s,t) and the (w1, w2) loop (PNG)");
        return [args, &global] {
          io::ConfigDocument document =
              kinematics::open_trial_document(args->config, args->overrides);
          // The config and every --set are validated as given, before the flags replace them,
          // so an invalid tracks.fps is reported even when --fps hides it.
          kinematics::read_trial_config(document);
          if (args->fps) {
            if (!(std::isfinite(*args->fps) && *args->fps > 0)) {
              throw InputError("--fps " + io::format_double(*args->fps) +
                               ": must be a finite frame rate > 0 (Hz)");
            }
            document.set("tracks.fps=" + io::format_double(*args->fps));
          }
          if (args->pcutoff) {
            if (!(*args->pcutoff >= 0.0 && *args->pcutoff <= 1.0)) {
              throw InputError("--pcutoff " + io::format_double(*args->pcutoff) +
                               ": must be in [0, 1]");
            }
            document.set("tracks.pcutoff=" + io::format_double(*args->pcutoff));
          }
          if (!args->individual.empty()) {
            document.set("tracks.individual=" + nlohmann::json(args->individual).dump());
          }
          const kinematics::TrialConfig config = kinematics::read_trial_config(document);
          if (!(config.fps > 0.0)) {
            throw InputError(args->tracks +
                             ": frame rate: not given or zero (set --fps or tracks.fps)");
          }
          io::RunInfo run{global.command_line, document.resolved()};
          io::OutputSet output(args->out);
          std::unique_ptr<io::Progress> progress;
          kinematics::FitProgress fit;
          fit.start = [&progress, &global](std::size_t total) {
            progress =
                std::make_unique<io::Progress>("analyze: fit over frames", total, !global.quiet);
          };
          fit.advance = [&progress](std::size_t n) {
            if (progress) progress->advance(n);
          };
          // Unless a thread count is asked for, fewer threads than cores on a busy machine: the
          // cores minus the 15-minute load average, at least one, fixed once (on a shared
          // machine, threads that wait for a core slow the frames' parallel loops;
          // docs/performance.md). Fixed rather than OpenMP's dynamic adjustment, whose growing
          // team would start new threads bound by the start's placement (thread_placement.hpp).
          // The output is the same for any thread count. The count is restored after the trial:
          // `paper` runs several commands in one process, each from the whole team.
          struct RestoreThreads {
            int threads = omp_get_max_threads();
            ~RestoreThreads() { omp_set_num_threads(threads); }
          } restore_threads;
          if (std::getenv("OMP_NUM_THREADS") == nullptr && std::getenv("OMP_DYNAMIC") == nullptr) {
            std::array<double, 3> load{};
            if (getloadavg(load.data(), 3) == 3) {
              const int busy = static_cast<int>(std::floor(load[2]));
              omp_set_num_threads(std::max(1, restore_threads.threads - busy));
            }
          }
          grow_heap_in_huge_pages();
          const kinematics::TrialReport report = kinematics::run_trial(args->tracks, config, fit);
          if (progress) progress->finish();
          const kinematics::TrialAnalysis& analysis = report.wave;
          write_analysis(report, output.folder(), run);
          for (const auto& w : analysis.warnings) std::cerr << "undulate: warning: " << w << '\n';
          commit_with_figures(output, args->figures, "plot_analysis.py",
                              {output.folder().string()});
          std::cout << nlohmann::json{{"xi", analysis.xi},
                                      {"sigma", analysis.loop.sigma},
                                      {"direction", analysis.loop.head_to_tail ? "head_to_tail"
                                                                               : "tail_to_head"},
                                      {"frequency_hz", analysis.frequency_hz},
                                      {"quality", analysis.quality}}
                           .dump()
                    << '\n';
        };
      }};
}

}  // namespace undulate::cli
