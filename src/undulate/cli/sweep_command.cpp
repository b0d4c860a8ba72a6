#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/sweep.hpp"

namespace undulate::cli {
namespace {

// The library names the text it could not read; the CLI adds the flag.
mechanics_io::SweepAxis parse_vary(const std::string& text) {
  try {
    return mechanics_io::parse_sweep_axis(text);
  } catch (const InputError& error) {
    throw InputError("--vary " + std::string(error.what()));
  }
}

}  // namespace

Command sweep_command() {
  return {"sweep", "gait displacement over a grid of gait fields and model keys (resumable)",
          [](CLI::App& app, const GlobalOptions& global) {
            struct Arguments {
              ModelArguments model;
              std::string gait;
              std::vector<std::string> vary;
              int steps = 400;
            };
            auto args = std::make_shared<Arguments>();
            add_model_arguments(app, args->model, "results/sweep");
            app.add_option("--gait", args->gait, "base gait SPEC (see `undulate gait --help`)")
                ->required();
            app.add_option("--vary", args->vary,
                           "KEY=START:STOP:COUNT or KEY=v1,v2,...; KEY a gait field (sigma, psi, "
                           "a, angle, ...) or a model key path (limbs.gamma, "
                           "body.spatial_frequency, ...); repeat for a grid of every combination")
                ->required()
                ->allow_extra_args(false);
            app.add_option("--steps", args->steps, "integration steps per cycle")
                ->check(CLI::Range(2, 1000000))
                ->capture_default_str();
            return [args, &global] {
              std::vector<mechanics_io::SweepAxis> axes;
              for (const auto& text : args->vary) axes.push_back(parse_vary(text));
              mechanics::GaitOptions options;
              options.integration.steps = args->steps;
              options.estimate_error = false;
              const ModelArguments model = args->model;
              const mechanics_io::Sweep sweep{mechanics_io::SweepModel([model] {
                                                return mechanics_io::open_model_document(
                                                    model.model, model.overrides);
                                              }),
                                              mechanics_io::SweepGait(args->gait), axes, options};
              if (!global.root) {  // another rank of an MPI job: evaluate what the first hands out
                mechanics_io::run_sweep(sweep, {}, {}, {}, *global.tasks);
                return;
              }

              io::RunInfo run{global.command_line, {}};
              mechanics_io::load_model(model.model, model.overrides, &run.parameters);
              nlohmann::json axes_json = nlohmann::json::array();
              for (const auto& axis : axes) {
                axes_json.push_back({{"key", axis.key}, {"values", axis.values}});
              }
              run.parameters["sweep"] = {{"axes", axes_json},
                                         {"order", "the last axis varies fastest"},
                                         {"gait", args->gait},
                                         {"steps", options.integration.steps}};

              io::OutputSet output(model.out);
              const std::filesystem::path out = output.folder();
              // Beside the target, like the staging folder, so it outlives an interrupted run.
              const std::filesystem::path target = output.target();
              const std::filesystem::path journal =
                  target.parent_path() / ("." + target.filename().string() + ".sweep-journal");
              io::Progress progress("sweep", sweep.size(), !global.quiet);
              const auto [columns, rows] = mechanics_io::run_sweep(
                  sweep, run.parameters.dump(), journal, [&progress] { progress.advance(); },
                  *global.tasks);
              progress.finish();

              std::vector<std::vector<std::string>> cells;
              std::size_t best = rows.size();
              std::size_t failed = 0;
              const std::size_t exact_x = axes.size();
              for (std::size_t i = 0; i < rows.size(); ++i) {
                cells.push_back(rows[i].cells);
                if (!rows[i].ok) {
                  ++failed;
                  continue;
                }
                if (best == rows.size() ||
                    std::stod(rows[i].cells[exact_x]) > std::stod(rows[best].cells[exact_x])) {
                  best = i;
                }
              }
              // Points whose Stokes estimate crossed a ridge of H (stokes_smooth = 0).
              std::size_t smooth_column = 0;
              while (columns[smooth_column].name != "stokes_smooth") ++smooth_column;
              std::size_t rough = 0;
              for (const auto& row : rows) {
                rough += row.ok && row.cells[smooth_column] == "0" ? 1 : 0;
              }
              io::write_csv_text(out / "sweep.csv", columns, cells, run);
              nlohmann::json summary = io::provenance(run);
              summary["points"] = rows.size();
              summary["failed_points"] = failed;
              summary["stokes_not_smooth_points"] = rough;
              summary["columns"] = io::describe_columns(columns);
              nlohmann::json best_json = nullptr;
              if (best < rows.size()) {
                best_json = nlohmann::json::object();
                for (std::size_t c = 0; c < columns.size() - 1; ++c) {
                  best_json[columns[c].name] = std::stod(rows[best].cells[c]);
                }
              }
              summary["best_forward"] = best_json;
              io::write_json(out / "sweep.json", summary);
              output.commit();
              std::filesystem::remove(journal);
              std::cout << best_json.dump() << '\n';
              if (rough > 0) {
                std::cerr << "undulate sweep: warning: " << rough << " of " << rows.size()
                          << " points have a height function that is not smooth on their loop "
                             "(stokes_smooth 0 in sweep.csv; docs/mechanics.md, \"Gaits and "
                             "displacement\")\n";
              }
              if (failed > 0) {
                for (const auto& row : rows) {
                  if (!row.ok) {
                    throw ComputationError(
                        std::to_string(failed) + " of " + std::to_string(rows.size()) +
                        " sweep points failed (see the status column of " +
                        (target / "sweep.csv").string() + "); first: " + row.status);
                  }
                }
              }
            };
          },
          true};
}

}  // namespace undulate::cli
