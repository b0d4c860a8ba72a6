#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/cli/mechanics_output.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/results.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/report.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::cli {

// The main job on built-in defaults, until the paper-reproduction command lands: the Purcell
// swimmer's validation numbers, one head-to-tail travelling wave under each force law, and a
// synthetic tracked trial (known xi = 0.65, sigma = 0.5, 1 % noise) through the kinematics.
Command demo_command() {
  return {
      "demo",
      "built-in demonstration: Purcell field and gait, serpenoid under three laws, a synthetic "
      "trial",
      [](CLI::App& app, const GlobalOptions& global) {
        auto out = std::make_shared<std::string>("results/demo");
        app.add_option("--out", *out, "output folder")->capture_default_str();
        return [out, &global] {
          io::OutputSet output(*out);
          const std::filesystem::path root = output.folder();
          nlohmann::json summary = nlohmann::json::object();
          {
            io::RunInfo run{global.command_line, {}};
            const auto model = mechanics_io::load_model("purcell-viscous", {}, &run.parameters);
            run_field(model, mechanics_io::load_refined_model("purcell-viscous", {}, model),
                      default_grid(model, std::nullopt), root / "purcell-viscous", run, global);
            summary["purcell-viscous"] =
                run_gait(model, mechanics_io::parse_gait("circle:r=1"), mechanics::GaitOptions{},
                         root / "purcell-viscous", run, global)["displacement"];
          }
          for (const char* preset :
               {"serpenoid-viscous", "serpenoid-coulomb", "serpenoid-granular"}) {
            io::RunInfo run{global.command_line, {}};
            const auto model = mechanics_io::load_model(preset, {}, &run.parameters);
            summary[preset] =
                run_gait(model, mechanics_io::parse_gait("circle:r=5,direction=cw"),
                         mechanics::GaitOptions{}, root / preset, run, global)["displacement"];
          }
          {
            const kinematics::SyntheticTrial spec = kinematics::synthetic_quadruped();
            const std::string tracks = (root / "synthetic_trial_dlc.csv").string();
            io::write_deeplabcut_csv(tracks, kinematics::make_synthetic_trial(spec));
            io::ConfigDocument document =
                io::ConfigDocument::parse(kinematics::synthetic_trial_toml(spec), "demo trial");
            const auto config = kinematics::read_trial_config(document);
            io::RunInfo run{global.command_line, document.resolved()};
            const auto report = kinematics::run_trial(tracks, config);
            const auto& analysis = report.wave;
            io::ensure_folder(root / "synthetic-trial");
            nlohmann::json result = io::provenance(run);
            result.update(kinematics::analysis_summary(analysis));
            // Name the file where it will be, not where it is staged.
            result["source"] = *out + "/synthetic_trial_dlc.csv";
            result["truth"] = {
                {"xi", spec.xi}, {"sigma", spec.sigma}, {"frequency_hz", spec.frequency_hz}};
            io::write_json(root / "synthetic-trial" / "summary.json", result);
            summary["synthetic-trial"] = {
                {"xi", analysis.xi}, {"sigma", analysis.loop.sigma}, {"truth", result["truth"]}};
          }
          output.commit();
          std::cout << summary.dump(2) << '\n';
        };
      }};
}

}  // namespace undulate::cli
