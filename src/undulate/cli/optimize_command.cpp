#include <algorithm>
#include <functional>
#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics/optimize.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/optimize_report.hpp"
#include "undulate/mechanics_io/report.hpp"

namespace undulate::cli {
namespace {

// The library names the option and the text it could not read ("fix psi=3: ..."); the CLI adds
// the dashes of its flag ("--fix psi=3: ..."), as parse_gait_flag does for --gait.
void parse_flag(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& error) {
    throw InputError(std::string("--") + error.what());
  }
}

// The flags as typed that set an OptimizeOptions parameter ("fixed.cx" → `--fix cx=1e308`), for
// check_optimize_options' errors; empty where the value is the default.
std::string flags_for(const std::string& parameter, const std::vector<std::string>& fix,
                      const std::string& amplitude, int starts, int grid, int max_evaluations) {
  if (parameter.rfind("fixed.", 0) == 0) {
    const std::string key = parameter.substr(6) + "=";
    std::string flag;
    for (const auto& text : fix) {
      if (text.rfind(key, 0) == 0) flag = "--fix " + text;  // the last one counts
    }
    return flag;
  }
  if (parameter == "amplitude" && !amplitude.empty()) return "--amplitude " + amplitude;
  if (parameter == "amplitude") {
    // The default bounds: what leaves no room for them is the fixed centre, σ or angle.
    std::string flags;
    for (const char* key : {"cx", "cy", "sigma", "angle"}) {
      const std::string flag =
          flags_for(std::string("fixed.") + key, fix, amplitude, starts, grid, max_evaluations);
      if (!flag.empty()) flags += (flags.empty() ? "" : " ") + flag;
    }
    return flags;
  }
  if (parameter == "starts") return "--starts " + std::to_string(starts);
  if (parameter == "field_points") return "--grid " + std::to_string(grid);
  if (parameter == "max_evaluations") return "--max-evaluations " + std::to_string(max_evaluations);
  return "";
}

}  // namespace

Command optimize_command() {
  return {
      "optimize", "the gait of a family that maximises forward displacement per cycle (NLopt)",
      [](CLI::App& app, const GlobalOptions& global) {
        struct Arguments {
          ModelArguments model;
          std::string family = "ellipse";
          std::vector<std::string> fix;
          std::vector<std::string> free;
          std::string objective = "exact";
          std::string amplitude;
          bool per_path_length = false;
          bool no_tipover = false;
          std::vector<std::string> avoid;
          int starts = 8;
          int grid = 101;
          int max_evaluations = 400;
          int steps = 1000;
        };
        auto args = std::make_shared<Arguments>();
        add_model_arguments(app, args->model, "results/optimize");
        app.add_option("--family", args->family,
                       "gait family: ellipse (a, sigma, angle, cx, cy) or fourier:K (K harmonics)")
            ->capture_default_str();
        app.add_option("--fix", args->fix,
                       "fix a parameter: a=6, sigma=0.5, angle=45 (deg), cx=0, cy=0, "
                       "direction=cw|ccw (repeatable; default cx, cy at the window's centre and "
                       "direction=cw, a head-to-tail wave)")
            ->allow_extra_args(false);
        app.add_option("--free", args->free,
                       "free a parameter fixed by default: cx, cy or direction (repeatable)")
            ->allow_extra_args(false);
        app.add_option("--objective", args->objective,
                       "exact: the Stokes search, then its best start polished with the exact "
                       "displacement; stokes: the interpolated integral of H_x alone")
            ->check(CLI::IsMember({"stokes", "exact"}))
            ->capture_default_str();
        app.add_flag("--per-path-length", args->per_path_length,
                     "maximise displacement per unit path length in shape space");
        app.add_option("--amplitude", args->amplitude,
                       "MIN:MAX bounds of a (Fourier: of every coefficient); default 0.05 h:h, h "
                       "the smaller half-width of the model's field window");
        app.add_option("--avoid", args->avoid,
                       "constraints on the loop, comma-separated: tipover (never tips over; "
                       "models with legs), collision (the body never crosses itself)")
            ->delimiter(',')
            ->check(CLI::IsMember({"tipover", "collision"}))
            ->allow_extra_args(false);
        app.add_flag("--no-tipover", args->no_tipover, "the same as --avoid tipover");
        app.add_option("--starts", args->starts, "deterministic starts (Halton points)")
            ->check(CLI::Range(1, 1000))
            ->capture_default_str();
        app.add_option("--grid", args->grid,
                       "points per axis of the Stokes objective's field over the window")
            ->check(CLI::Range(4, 2001))
            ->capture_default_str();
        app.add_option("--max-evaluations", args->max_evaluations,
                       "objective evaluations per start (NLopt maxeval)")
            ->check(CLI::Range(1, 1000000))
            ->capture_default_str();
        app.add_option("--steps", args->steps,
                       "integration steps of the optimum's final exact evaluation")
            ->check(CLI::Range(2, 10000000))
            ->capture_default_str();
        return [args, &global] {
          io::RunInfo run{global.command_line, {}};
          const auto model =
              mechanics_io::load_model(args->model.model, args->model.overrides, &run.parameters);
          mechanics::OptimizeOptions options = mechanics::default_optimize_options(model);
          parse_flag([&] { mechanics_io::parse_family(args->family, options); });
          for (const auto& key : args->free) {
            parse_flag([&] { mechanics_io::apply_free(key, options); });
          }
          for (const auto& text : args->fix) {
            parse_flag([&] { mechanics_io::apply_fix(text, options); });
          }
          if (!args->amplitude.empty()) {
            parse_flag([&] { mechanics_io::parse_amplitude(args->amplitude, options); });
          }
          options.objective = args->objective == "exact" ? mechanics::OptimizeObjective::exact
                                                         : mechanics::OptimizeObjective::stokes;
          options.per_path_length = args->per_path_length;
          auto avoids = [&](const char* what) {
            return std::find(args->avoid.begin(), args->avoid.end(), what) != args->avoid.end();
          };
          options.no_tipover = args->no_tipover || avoids("tipover");
          options.no_collision = avoids("collision");
          options.starts = args->starts;
          options.field_points = args->grid;
          options.max_evaluations = args->max_evaluations;
          options.report.integration.steps = args->steps;
          // Options that cannot work (a centre outside the window, an amplitude no loop in it can
          // have) are refused before anything is computed, naming the flag.
          try {
            mechanics::check_optimize_options(options);
          } catch (const mechanics::OptimizeOptionError& error) {
            const std::string flag = flags_for(error.parameter(), args->fix, args->amplitude,
                                               args->starts, args->grid, args->max_evaluations);
            const bool window = error.detail().find("search window") != std::string::npos;
            throw InputError((flag.empty() ? "optimize" : flag) + ": " + error.detail() +
                             (window ? "; the window is the model's field.r1, field.r2" : ""));
          }

          io::OutputSet output(args->model.out);
          const std::filesystem::path out = output.folder();
          io::Progress field_progress("optimize: field " + model.name,
                                      static_cast<std::size_t>(args->grid) * args->grid,
                                      !global.quiet && !model.limbs.depends_on_phase());
          options.on_field_point = [&field_progress] { field_progress.advance(); };
          const std::size_t runs =
              static_cast<std::size_t>(args->starts) * (options.clockwise ? 1 : 2) +
              (options.objective == mechanics::OptimizeObjective::exact ? 1 : 0);
          std::unique_ptr<io::Progress> run_progress;
          options.on_run = [&] {
            field_progress.finish();
            if (!run_progress) {
              run_progress =
                  std::make_unique<io::Progress>("optimize: starts", runs, !global.quiet);
            }
            run_progress->advance();
          };
          const mechanics::OptimizeSummary summary = mechanics::optimize_gait(model, options);
          if (run_progress) run_progress->finish();

          nlohmann::json document = io::provenance(run);
          document.update(mechanics_io::optimize_summary(model, options, summary));
          if (!summary.success) {
            // No result set: optimize.json alone, marked failed, as the failure record (its
            // history says why each run stopped), and no manifest claiming a complete set.
            io::write_json(out / "optimize.json", document);
            output.commit_failure();
            throw ComputationError("optimize: " + summary.message + " (history in " +
                                   (output.target() / "optimize.json").string() + ")");
          }
          io::write_csv(out / "gait_loop.csv", mechanics_io::loop_columns(model),
                        mechanics_io::loop_rows(model, *summary.gait, 200), run);
          io::write_json(out / "optimize.json", document);
          output.commit();
          const auto& optimum = document["optimum"];
          std::cout << nlohmann::json{{"spec", optimum["spec"]},
                                      {"objective", optimum["objective"]},
                                      {"exact_x", optimum["exact_x"]},
                                      {"stokes_x", optimum["stokes_x"]}}
                           .dump()
                    << '\n';
        };
      }};
}

}  // namespace undulate::cli
