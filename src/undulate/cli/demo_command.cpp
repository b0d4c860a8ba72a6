#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/cli/mechanics_output.hpp"
#include "undulate/io/atomic_file.hpp"

namespace undulate::cli {

// The main job on built-in defaults, until the paper-reproduction command lands: the Purcell
// swimmer's validation numbers, and one head-to-tail travelling wave under each force law.
Command demo_command() {
  return {"demo", "built-in demonstration: Purcell field and gait, serpenoid under three laws",
          [](CLI::App& app, const GlobalOptions& global) {
            auto out = std::make_shared<std::string>("results/demo");
            app.add_option("--out", *out, "output folder")->capture_default_str();
            return [out, &global] {
              const std::filesystem::path root = *out;
              io::ensure_folder(root);
              nlohmann::json summary = nlohmann::json::object();
              {
                io::RunInfo run{global.command_line, {}};
                const auto model = mechanics::load_model("purcell-viscous", {}, &run.parameters);
                run_field(model, default_grid(model, std::nullopt), root / "purcell-viscous", run,
                          global);
                summary["purcell-viscous"] =
                    run_gait(model, mechanics::parse_gait("circle:r=1"), mechanics::GaitOptions{},
                             root / "purcell-viscous", run)["displacement"];
              }
              for (const char* preset :
                   {"serpenoid-viscous", "serpenoid-coulomb", "serpenoid-granular"}) {
                io::RunInfo run{global.command_line, {}};
                const auto model = mechanics::load_model(preset, {}, &run.parameters);
                summary[preset] =
                    run_gait(model, mechanics::parse_gait("circle:r=5,direction=cw"),
                             mechanics::GaitOptions{}, root / preset, run)["displacement"];
              }
              std::cout << summary.dump(2) << '\n';
            };
          }};
}

}  // namespace undulate::cli
