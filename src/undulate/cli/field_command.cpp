#include <memory>
#include <optional>

#include "undulate/cli/command.hpp"
#include "undulate/cli/figures.hpp"
#include "undulate/cli/mechanics_output.hpp"
#include "undulate/core/error.hpp"
#include "undulate/mechanics/linear_connection.hpp"
#include "undulate/mechanics_io/field_tasks.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/report.hpp"

namespace undulate::cli {

Command field_command() {
  return {
      "field", "connection A(r) and height function H(r) on a shape-space grid",
      [](CLI::App& app, const GlobalOptions& global) {
        struct Arguments {
          ModelArguments model;
          std::optional<int> grid;
          std::string gait;
          bool figures = false;
        };
        auto args = std::make_shared<Arguments>();
        add_model_arguments(app, args->model, "results/field");
        app.add_option("--grid", args->grid, "grid points per axis (default: the model's)")
            ->check(CLI::Range(2, 2001));
        app.add_option("--gait", args->gait, "a gait SPEC to draw on the figures");
        app.add_flag("--figures", args->figures,
                     "draw the vector field and height function (PNG, matplotlib)");
        return [args, &global] {
          grow_heap_in_huge_pages();
          if (!global.root) {  // another rank of an MPI job: evaluate the rows handed out
            const auto model = mechanics_io::load_model(args->model.model, args->model.overrides);
            mechanics_io::compute_field(model, default_grid(model, args->grid), {}, *global.tasks);
            return;
          }
          io::RunInfo run{global.command_line, {}};
          const auto model =
              mechanics_io::load_model(args->model.model, args->model.overrides, &run.parameters);
          const auto grid = default_grid(model, args->grid);
          run.parameters["grid"] = {{"r1", grid.r1}, {"r2", grid.r2}, {"points", grid.points1}};
          // A linear connection's vector cos and sin (libmvec, a few tenths of a millisecond to
          // load) are loaded beside the opening of the output folder. Not beside the model's
          // reading: a computed frame (minimum perturbation) runs on the whole team.
          std::optional<io::OutputSet> output;
          run_beside([&] { output.emplace(args->model.out); },
                     [] { mechanics::LinearConnection::has_vector_functions(); });
          const std::filesystem::path out = output->folder();
          std::vector<std::string> plot_args = {out.string()};
          if (!args->gait.empty()) {
            const auto gait = parse_gait_flag(args->gait);
            io::write_csv(out / "gait_loop.csv", mechanics_io::loop_columns(model),
                          mechanics_io::loop_rows(model, gait, 200), run);
            plot_args.push_back((out / "gait_loop.csv").string());
          }
          run_field(
              model,
              mechanics_io::load_refined_model(args->model.model, args->model.overrides, model),
              grid, out, run, global);
          commit_with_figures(*output, args->figures, "plot_field.py", plot_args);
        };
      },
      true};
}

}  // namespace undulate::cli
