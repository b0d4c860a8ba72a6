#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/cli/figures.hpp"
#include "undulate/cli/mechanics_output.hpp"

namespace undulate::cli {

Command gait_command() {
  return {
      "gait", "net displacement of a gait: exact SE(2) integration, linear connection, Stokes",
      [](CLI::App& app, const GlobalOptions& global) {
        struct Arguments {
          ModelArguments model;
          std::string gait;
          int steps = 1000;
          bool figures = false;
        };
        auto args = std::make_shared<Arguments>();
        add_model_arguments(app, args->model, "results/gait");
        app.add_option("--gait", args->gait,
                       "gait SPEC: circle:r=1 | ellipse:a=6,sigma=0.5,angle=45,direction=cw | "
                       "sinusoid:A=0.8,psi=90 | fourier:c0=0;0,a1=1;0,b1=0;1 | file:DIR/shape.csv")
            ->required();
        app.add_option("--steps", args->steps, "integration steps per cycle (Magnus, order 4)")
            ->check(CLI::Range(2, 10000000))
            ->capture_default_str();
        app.add_flag("--figures", args->figures,
                     "also compute the field and draw it with the gait (PNG)");
        return [args, &global] {
          io::RunInfo run{global.command_line, {}};
          const auto model =
              mechanics_io::load_model(args->model.model, args->model.overrides, &run.parameters);
          const auto gait = parse_gait_flag(args->gait);
          mechanics::GaitOptions options;
          options.integration.steps = args->steps;
          run.parameters["gait"] = args->gait;
          run.parameters["steps"] = args->steps;
          io::OutputSet output(args->model.out);
          const std::filesystem::path out = output.folder();
          const nlohmann::json summary = run_gait(model, gait, options, out, run, global);
          const bool figures = args->figures && model.body.shape_dim() == 2;
          if (figures) {
            run_field(
                model,
                mechanics_io::load_refined_model(args->model.model, args->model.overrides, model),
                default_grid(model, std::nullopt), out, run, global);
          }
          commit_with_figures(output, figures, "plot_field.py",
                              {out.string(), (out / "gait_loop.csv").string()});
          std::cout << summary["displacement"].dump() << '\n';
        };
      }};
}

}  // namespace undulate::cli
