#include <exception>
#include <iostream>
#include <memory>
#include <mutex>

#include "undulate/cli/command.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics/displacement.hpp"

namespace undulate::cli {
namespace {

// KEY=START:STOP:COUNT → the values (COUNT ≥ 2, evenly spaced, both ends included).
std::pair<std::string, std::vector<double>> parse_vary(const std::string& text) {
  const std::string label = "--vary " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(label + ": expected KEY=START:STOP:COUNT");
  const std::string key = text.substr(0, eq);
  const std::string range = text.substr(eq + 1);
  const auto c1 = range.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : range.find(':', c1 + 1);
  double start = 0, stop = 0, count = 0;
  if (c2 == std::string::npos || !io::parse_double(range.substr(0, c1), start) ||
      !io::parse_double(range.substr(c1 + 1, c2 - c1 - 1), stop) ||
      !io::parse_double(range.substr(c2 + 1), count)) {
    throw InputError(label + ": expected KEY=START:STOP:COUNT with numbers");
  }
  if (count < 2 || count > 100000 || count != std::floor(count)) {
    throw InputError(label + ": COUNT must be a whole number from 2 to 100000");
  }
  std::vector<double> values;
  for (int i = 0; i < static_cast<int>(count); ++i)
    values.push_back(start + (stop - start) * i / (count - 1));
  return {key, values};
}

}  // namespace

Command sweep_command() {
  return {"sweep", "gait displacement over a range of one gait or model parameter",
          [](CLI::App& app, const GlobalOptions& global) {
            struct Arguments {
              ModelArguments model;
              std::string gait;
              std::string vary;
              int steps = 400;
            };
            auto args = std::make_shared<Arguments>();
            add_model_arguments(app, args->model, "results/sweep");
            app.add_option("--gait", args->gait, "base gait SPEC (see `undulate gait --help`)")
                ->required();
            app.add_option("--vary", args->vary,
                           "KEY=START:STOP:COUNT; KEY a gait field (sigma, psi, a, angle, …) or a "
                           "model key path (substrate.drag_ratio, body.spatial_frequency, …)")
                ->required();
            app.add_option("--steps", args->steps, "integration steps per cycle")
                ->check(CLI::Range(2, 1000000))
                ->capture_default_str();
            return [args, &global] {
              const auto [key, values] = parse_vary(args->vary);
              const bool model_key = key.find('.') != std::string::npos;
              io::RunInfo run{global.command_line, {}};
              mechanics::load_model(args->model.model, args->model.overrides, &run.parameters);
              run.parameters["sweep"] = {
                  {"key", key}, {"values", values}, {"gait", args->gait}, {"steps", args->steps}};
              mechanics::GaitOptions options;
              options.integration.steps = args->steps;
              options.estimate_error = false;
              std::vector<std::vector<double>> rows(values.size());
              // Per value, so the error reported is that of the first failing value in order.
              std::vector<std::exception_ptr> failures(values.size());
              io::Progress progress("sweep " + key, values.size(), !global.quiet);
              const auto count = static_cast<int>(values.size());
#pragma omp parallel for schedule(dynamic, 1)
              for (int i = 0; i < count; ++i) {
                try {
                  const std::string value = io::format_double(values[static_cast<std::size_t>(i)]);
                  std::vector<std::string> overrides = args->model.overrides;
                  if (model_key) overrides.push_back(key + "=" + value);
                  const auto model = mechanics::load_model(args->model.model, overrides);
                  const auto gait = mechanics::parse_gait(
                      model_key ? args->gait : mechanics::with_gait_field(args->gait, key, value));
                  mechanics::MechanicsWorkspace workspace;
                  const auto d = mechanics::gait_displacement(model, gait, options, workspace);
                  const double nan = std::numeric_limits<double>::quiet_NaN();
                  rows[static_cast<std::size_t>(i)] = {values[static_cast<std::size_t>(i)],
                                                       d.exact.x(),
                                                       d.exact.y(),
                                                       d.exact.theta(),
                                                       d.linear.x(),
                                                       d.linear.y(),
                                                       d.linear.theta(),
                                                       d.stokes ? d.stokes->x() : nan,
                                                       d.stokes ? d.stokes->y() : nan,
                                                       d.stokes ? d.stokes->z() : nan,
                                                       std::hypot(d.exact.x(), d.exact.y())};
                } catch (...) {
                  failures[static_cast<std::size_t>(i)] = std::current_exception();
                }
                progress.advance();
              }
              progress.finish();
              for (const auto& failure : failures) {
                if (failure) std::rethrow_exception(failure);
              }
              const std::filesystem::path out = args->model.out;
              io::ensure_folder(out);
              const std::vector<io::Column> columns = {
                  {key, "as the parameter"},         {"exact_x", "BL/cycle"},
                  {"exact_y", "BL/cycle"},           {"exact_theta", "rad/cycle"},
                  {"linear_x", "BL/cycle"},          {"linear_y", "BL/cycle"},
                  {"linear_theta", "rad/cycle"},     {"stokes_x", "BL/cycle"},
                  {"stokes_y", "BL/cycle"},          {"stokes_theta", "rad/cycle"},
                  {"speed_bl_per_cycle", "BL/cycle"}};
              io::write_csv(out / "sweep.csv", columns, rows, run);
              nlohmann::json summary = io::provenance(run);
              std::size_t best = 0;
              for (std::size_t i = 1; i < rows.size(); ++i) {
                if (rows[i][1] > rows[best][1]) best = i;
              }
              summary["best_forward"] = {{key, rows[best][0]}, {"exact_x", rows[best][1]}};
              summary["columns"] = io::describe_columns(columns);
              io::write_json(out / "sweep.json", summary);
              std::cout << summary["best_forward"].dump() << '\n';
            };
          }};
}

}  // namespace undulate::cli
