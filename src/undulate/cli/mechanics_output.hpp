#pragma once

#include <filesystem>
#include <optional>

#include "undulate/cli/command.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::cli {

/// Computes a field with a progress bar and writes DIR/field.json and DIR/field.csv; with a
/// `refined` model (load_refined_model) field.json carries the convergence diagnostic, and a
/// field whose H changes by more than the tolerance is warned about on stderr.
mechanics::Field run_field(const mechanics::Model& model,
                           const std::optional<mechanics::Model>& refined,
                           const mechanics::FieldGrid& grid, const std::filesystem::path& out,
                           const io::RunInfo& run, const GlobalOptions& global);

/// Evaluates a gait with a progress bar (unless --quiet) and writes DIR/gait.json and
/// DIR/gait_loop.csv; returns the summary JSON.
nlohmann::json run_gait(const mechanics::Model& model, const mechanics::FourierGait& gait,
                        const mechanics::GaitOptions& options, const std::filesystem::path& out,
                        const io::RunInfo& run, const GlobalOptions& global);

/// The model's default grid with `points` per axis when given.
/// parse_gait for a `--gait` value: the library's "gait SPEC: ..." errors name the flag.
mechanics::FourierGait parse_gait_flag(const std::string& spec);

mechanics::FieldGrid default_grid(const mechanics::Model& model, std::optional<int> points);

}  // namespace undulate::cli
