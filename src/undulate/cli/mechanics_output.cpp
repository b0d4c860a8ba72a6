#include "undulate/cli/mechanics_output.hpp"

#include <omp.h>

#include <functional>
#include <iomanip>
#include <iostream>

#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/progress.hpp"
#include "undulate/mechanics_io/field_tasks.hpp"
#include "undulate/mechanics_io/report.hpp"

namespace undulate::cli {

mechanics::FourierGait parse_gait_flag(const std::string& spec) {
  try {
    return mechanics_io::parse_gait(spec);
  } catch (const InputError& error) {
    // The library names a SPEC "gait SPEC"; a file: loop's errors name the file alone.
    const std::string what = error.what();
    throw InputError(what.rfind("gait ", 0) == 0 ? "--" + what : "--gait " + spec + ": " + what);
  }
}

mechanics::FieldGrid default_grid(const mechanics::Model& model, std::optional<int> points) {
  const int n = points.value_or(model.field.points);
  return {model.field.r1, model.field.r2, n, n};
}

mechanics::Field run_field(const mechanics::Model& model,
                           const std::optional<mechanics::Model>& refined,
                           const mechanics::FieldGrid& grid, const std::filesystem::path& out,
                           const io::RunInfo& run, const GlobalOptions& global) {
  io::ensure_folder(out);
  io::Progress progress("field " + model.name, static_cast<std::size_t>(grid.size()),
                        !global.quiet);
  // Its rows over this process's threads, or over the ranks of an MPI job (docs/parallel.md).
  const mechanics::Field field =
      mechanics_io::compute_field(model, grid, mechanics::ConnectionOptions{}, *global.tasks,
                                  [&progress] { progress.advance(); });
  progress.finish();
  nlohmann::json document = io::provenance(run);
  const auto summarise = [&] { document.update(mechanics_io::field_summary(model, field)); };
  // On two threads the summary (its Helmholtz-Hodge decomposition, on this thread alone) is
  // computed while the other thread formats the CSV's rows; on more, where the rows take less than
  // the decomposition on one thread, each in turn on all of them (docs/performance.md ¹⁸).
  const bool beside = omp_get_max_threads() <= 2;
  if (!beside) summarise();
  io::write_csv(out / "field.csv", mechanics_io::field_columns(model), field.points.size(),
                mechanics_io::field_row_filler(model, field), run,
                beside ? std::function<void()>(summarise) : nullptr);
  std::optional<mechanics::DiscretisationError> error;
  if (refined) error = mechanics::discretisation_error(model, *refined, grid);
  document["discretisation"] = mechanics_io::discretisation_summary(error);
  // Printed even with --quiet: maps that are not converged are a result.
  if (error && error->height.maxCoeff() > mechanics_io::kDiscretisationTolerance) {
    std::cerr << "undulate field: warning: H changes by " << std::fixed << std::setprecision(1)
              << 100.0 * error->height.maxCoeff() << std::defaultfloat
              << " % of its largest value between " << error->elements << " and "
              << error->refined_elements
              << " body elements: the maps may show discretisation (raise --set body.elements)\n";
  }
  io::write_json(out / "field.json", document);
  return field;
}

nlohmann::json run_gait(const mechanics::Model& model, const mechanics::FourierGait& gait,
                        const mechanics::GaitOptions& options, const std::filesystem::path& out,
                        const io::RunInfo& run, const GlobalOptions& global) {
  io::ensure_folder(out);
  mechanics::MechanicsWorkspace workspace;
  mechanics::GaitOptions reporting = options;
  io::Progress progress("gait " + model.name, mechanics::gait_work(model, gait, options),
                        !global.quiet);
  reporting.on_work = [&progress] { progress.advance(); };
  const auto result = mechanics::gait_displacement(model, gait, reporting, workspace);
  progress.finish();
  // Printed even with --quiet: a Stokes estimate the field map cannot reproduce is a result.
  if (result.stokes_parts && !result.stokes_parts->smooth) {
    std::cerr << "undulate gait: warning: " << result.stokes_parts->warning << '\n';
  }
  nlohmann::json document = io::provenance(run);
  const nlohmann::json summary = mechanics_io::gait_summary(model, gait, options, result);
  document.update(summary);
  io::write_csv(out / "gait_loop.csv", mechanics_io::loop_columns(model),
                mechanics_io::loop_rows(model, gait, 200), run);
  io::write_json(out / "gait.json", document);
  return summary;
}

}  // namespace undulate::cli
