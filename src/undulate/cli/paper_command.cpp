#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "undulate/cli/command.hpp"
#include "undulate/cli/figures.hpp"
#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/output_set.hpp"
#include "undulate/io/results.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::cli {
namespace {

namespace fs = std::filesystem;

// One undulate command of a stage, writing its output set to STAGE/NAME. `prepare`, if set,
// first writes the command's inputs (synthetic trials).
struct PaperJob {
  std::string name;
  std::vector<std::string> arguments;
  std::function<void()> prepare;
};

// A figure's worth of commands (docs/paper.md); stages are independent of one another.
struct PaperStage {
  std::string name;
  std::string title;
  std::vector<PaperJob> jobs;
};

std::string number(double value) {
  return io::format_double(value);
}

// Values START:STOP:COUNT as the sweep axis syntax spells them.
std::string range(double start, double stop, int count) {
  return number(start) + ":" + number(stop) + ":" + std::to_string(count);
}

// Perimeter of the ellipse with semi-axes 1 and s (Ramanujan's second approximation).
double ellipse_perimeter(double s) {
  const double h = std::pow((1.0 - s) / (1.0 + s), 2);
  return std::numbers::pi * (1.0 + s) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
}

// Synthetic tracked trials with known answers (paper Fig. 2): a standing-to-travelling series
// without feet, and a quadruped with the B. kadwa limb phase.
PaperJob synthetic_job(const std::string& name, kinematics::SyntheticTrial spec,
                       const fs::path& inputs) {
  const fs::path folder = inputs / name;
  return {
      name,
      {"analyze", (folder / "tracks.csv").string(), "--config", (folder / "trial.toml").string()},
      [spec, folder] {
        io::ensure_folder(folder);
        io::write_deeplabcut_csv((folder / "tracks.csv").string(),
                                 kinematics::make_synthetic_trial(spec));
        io::write_file_atomically(folder / "trial.toml", kinematics::synthetic_trial_toml(spec));
      }};
}

std::vector<PaperStage> paper_stages(bool quick, const fs::path& inputs) {
  const fs::path data = kDataDir;
  const int steps = quick ? 100 : 400;
  const std::string steps_text = std::to_string(steps);
  const int field_points = quick ? 41 : 81;
  const std::string grid = std::to_string(field_points);
  std::vector<PaperStage> stages;

  // C1, Fig. 2-3: the body wave from tracks, synthetic with known sigma and real.
  PaperStage kinematics{"kinematics", "C1 (Fig. 2-3): body wave, flatness and footfalls", {}};
  const std::vector<double> sigmas =
      quick ? std::vector<double>{0.0, 0.5, 1.0} : std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0};
  for (double sigma : sigmas) {
    kinematics::SyntheticTrial spec = kinematics::synthetic_quadruped();
    spec.feet = false;
    spec.sigma = sigma;
    kinematics.jobs.push_back(synthetic_job("synthetic-sigma-" + number(sigma), spec, inputs));
  }
  kinematics.jobs.push_back(
      synthetic_job("synthetic-quadruped", kinematics::synthetic_quadruped(), inputs));
  kinematics.jobs.push_back({"lamprey",
                             {"analyze", (data / "lamprey/lampreydata.csv").string(), "--config",
                              (data / "lamprey/trial.toml").string()},
                             {}});
  kinematics.jobs.push_back({"prickleback",
                             {"analyze", (data / "prickleback/XMUC02_Trial1_sleap-1.csv").string(),
                              "--config", (data / "prickleback/trial.toml").string()},
                             {}});
  stages.push_back(std::move(kinematics));

  // C2, Fig. 4c: height functions with and without limb pairs; displacement against sigma.
  PaperStage fig4c{"fig4c", "C2 (Fig. 4c): the lizard's height functions and the best ellipse", {}};
  for (const char* model : {"lizard-kadwa", "lizard-fore-only", "lizard-hind-only"}) {
    fig4c.jobs.push_back({std::string("field-") + model, {"field", model, "--grid", grid}, {}});
  }
  fig4c.jobs.push_back(
      {"field-limbless",
       {"field", "serpenoid-granular", "--set", "body.spatial_frequency=0.65", "--grid", grid},
       {}});
  const int sigma_count = quick ? 6 : 11;
  const std::string angles = quick ? range(0, 150, 6) : range(0, 165, 12);
  fig4c.jobs.push_back(
      {"sigma-amplitude",
       {"sweep", "lizard-kadwa", "--gait", "ellipse:a=6,direction=cw", "--vary",
        "sigma=" + range(0, 1, sigma_count), "--vary", "angle=" + angles, "--steps", steps_text},
       {}});
  // Fixed path length in shape space: that of the a = 6, sigma = 0.5 ellipse.
  for (int k = 0; k < sigma_count; ++k) {
    const double sigma = static_cast<double>(k) / (sigma_count - 1);
    const double a = 6.0 * ellipse_perimeter(0.5) / ellipse_perimeter(sigma);
    fig4c.jobs.push_back({"sigma-path-" + number(sigma),
                          {"sweep", "lizard-kadwa", "--gait",
                           "ellipse:a=" + number(a) + ",sigma=" + number(sigma) + ",direction=cw",
                           "--vary", "angle=" + angles, "--steps", steps_text},
                          {}});
  }
  stages.push_back(std::move(fig4c));

  // C3, Fig. 5c: speed against the weight share for pace, lateral sequence and trot.
  stages.push_back({"fig5c",
                    "C3 (Fig. 5c): speed against the weight share gamma",
                    {{"gamma",
                      {"sweep", "lizard-kadwa", "--gait", "circle:r=5,direction=cw", "--vary",
                       "limbs.gamma=" + range(0, 1, quick ? 6 : 21), "--vary",
                       "body.spatial_frequency=1,0.75,0.5", "--vary", "limbs.length=0.05,0.17,0.30",
                       "--steps", steps_text},
                      {}}}});

  // C4, Fig. 7-8: the robot with and without belly plates. Without them it stands on point feet
  // and its numbers need a small regulariser (docs/claims.md, C4).
  const std::string psi = quick ? "psi=0,10,30,60,90,120,150,180" : "psi=" + range(0, 180, 19);
  const std::string robot_gait = "sinusoid:A=0.8,psi=0";
  const std::vector<std::string> small_epsilon = {"--set", "solver.regulariser=1e-6"};
  auto robot_jobs = [&](const std::vector<std::string>& law, const std::string& tolerance) {
    std::vector<PaperJob> jobs;
    for (const char* model : {"robot-belly", "robot-nobelly"}) {
      std::vector<std::string> settings = law;
      if (std::string(model) == "robot-nobelly") {
        settings.insert(settings.end(), small_epsilon.begin(), small_epsilon.end());
        if (!tolerance.empty()) settings.insert(settings.end(), {"--set", tolerance});
      }
      std::vector<std::string> field = {"field", model, "--grid", grid};
      field.insert(field.end(), settings.begin(), settings.end());
      jobs.push_back({std::string("field-") + model, field, {}});
      std::vector<std::string> sweep = {"sweep",  model, "--gait",  robot_gait,
                                        "--vary", psi,   "--steps", steps_text};
      sweep.insert(sweep.end(), settings.begin(), settings.end());
      jobs.push_back({std::string("psi-") + model, sweep, {}});
    }
    return jobs;
  };
  stages.push_back(
      {"fig7", "C4 (Fig. 7-8): the robot with and without belly plates", robot_jobs({}, "")});

  // C5, Fig. S2: C2, C3 and C4 under the Coulomb and viscous laws (granular: the stages above).
  PaperStage laws{"figS2", "C5 (Fig. S2): the conclusions under three force laws", {}};
  const std::vector<std::pair<std::string, std::string>> other_laws = {
      {"coulomb", "substrate={law=\"coulomb\", mu_t=2.0, mu_f=1.0, mu_b=1.5}"},
      {"viscous", "substrate={law=\"viscous\", drag_ratio=2.0}"}};
  for (const auto& [law, table] : other_laws) {
    const std::vector<std::string> set = {"--set", table};
    for (const auto& job : stages[1].jobs) {
      if (job.arguments.front() != "field") continue;
      std::vector<std::string> arguments = job.arguments;
      arguments.insert(arguments.end(), set.begin(), set.end());
      laws.jobs.push_back({law + "-" + job.name, arguments, {}});
    }
    std::vector<std::string> gamma = stages[2].jobs.front().arguments;
    gamma.insert(gamma.end(), set.begin(), set.end());
    laws.jobs.push_back({law + "-gamma", gamma, {}});
    for (auto& job : robot_jobs(set, "solver.tolerance=1e-10")) {
      job.name = law + "-" + job.name;
      laws.jobs.push_back(std::move(job));
    }
  }
  stages.push_back(std::move(laws));
  return stages;
}

int run_undulate(const std::vector<std::string>& arguments) {
  std::vector<std::string> strings = {"undulate"};
  strings.insert(strings.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& s : strings) argv.push_back(s.data());
  // Each command's one-line summary on stdout is for a person at a prompt, not for the paper.
  std::ostringstream summary;
  std::streambuf* const stdout_buffer = std::cout.rdbuf(summary.rdbuf());
  const int code = run(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(stdout_buffer);
  return code;
}

// The command as a reader would retype it, with folders relative to the paper's output folder.
std::string display(const std::vector<std::string>& arguments, const fs::path& journal) {
  const std::string prefix = journal.string() + "/";
  std::string line = "undulate";
  for (std::string argument : arguments) {
    for (std::size_t at; (at = argument.find(prefix)) != std::string::npos;) {
      argument.erase(at, prefix.size());
    }
    line += " " + argument;
  }
  return line;
}

}  // namespace

Command paper_command() {
  return {"paper",
          "the paper's computational results: every figure's data, PNGs, report.md and report.html",
          [](CLI::App& app, const GlobalOptions& global) {
            struct Arguments {
              std::string out = "results/paper";
              bool quick = false;
            };
            auto args = std::make_shared<Arguments>();
            app.add_option("--out", args->out, "output folder")->capture_default_str();
            app.add_flag("--quick", args->quick,
                         "coarser grids, fewer sweep points and steps (under a minute on 2 cores)");
            return [args, &global] {
              io::OutputSet output(args->out);
              // Finished commands are kept beside the target, like a sweep's journal, so that a
              // rerun after an interruption redoes only what is missing.
              const fs::path target = output.target();
              const fs::path journal =
                  target.parent_path() / ("." + target.filename().string() + ".paper-journal");
              const nlohmann::json fingerprint = {{"undulate", kVersion}, {"quick", args->quick}};
              const fs::path fingerprint_file = journal / "journal.json";
              if (fs::exists(fingerprint_file)) {
                std::ifstream in(fingerprint_file);
                const auto recorded = nlohmann::json::parse(in, nullptr, false);
                if (recorded != fingerprint) fs::remove_all(journal);
              }
              io::ensure_folder(journal);
              io::write_file_atomically(fingerprint_file, fingerprint.dump() + "\n");

              const auto stages = paper_stages(args->quick, journal / "inputs");
              nlohmann::json manifest = {{"undulate", kVersion},
                                         {"command_line", global.command_line},
                                         {"quick", args->quick},
                                         {"stages", nlohmann::json::array()}};
              for (std::size_t i = 0; i < stages.size(); ++i) {
                const PaperStage& stage = stages[i];
                if (!global.quiet) {
                  std::cerr << "paper [" << i + 1 << "/" << stages.size() << "] " << stage.name
                            << ": " << stage.title << '\n';
                }
                nlohmann::json jobs = nlohmann::json::array();
                for (const PaperJob& job : stage.jobs) {
                  std::vector<std::string> arguments = job.arguments;
                  arguments.push_back("--out");
                  arguments.push_back((journal / stage.name / job.name).string());
                  // A finished command is kept only as it was committed (not edited or
                  // damaged since); otherwise it runs again.
                  if (!io::output_set_intact(journal / stage.name / job.name)) {
                    fs::remove_all(journal / stage.name / job.name);
                    if (job.prepare) job.prepare();
                    std::vector<std::string> command = arguments;
                    if (global.quiet) command.insert(command.begin(), "--quiet");
                    if (const int code = run_undulate(command); code != 0) {
                      throw ComputationError("paper: stage " + stage.name + ", " + job.name +
                                             " failed (exit " + std::to_string(code) +
                                             ", message above); rerun to resume");
                    }
                  }
                  jobs.push_back({{"name", job.name}, {"command", display(arguments, journal)}});
                }
                manifest["stages"].push_back(
                    {{"name", stage.name}, {"title", stage.title}, {"jobs", jobs}});
              }
              io::write_json(journal / "paper.json", manifest);
              if (!global.quiet) std::cerr << "paper: figures and report\n";
              run_plot_script("paper_report.py", {journal.string()});

              fs::remove(fingerprint_file);
              for (const auto& entry : fs::directory_iterator(journal)) {
                fs::rename(entry.path(), output.folder() / entry.path().filename());
              }
              output.commit();
              fs::remove_all(journal);
              std::cout << (target / "report.html").string() << '\n';
            };
          }};
}

}  // namespace undulate::cli
