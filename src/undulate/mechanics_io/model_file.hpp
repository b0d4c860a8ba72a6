#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "undulate/io/config.hpp"
#include "undulate/mechanics/model.hpp"

/// Model files: the TOML schema of docs/model-files.md read into a mechanics::Model.
namespace undulate::mechanics_io {

/// The widest field window read (`[field] r1`, `r2`), and the largest magnitude of a gait SPEC's
/// numbers: shape coordinates are curvature amplitudes (1/BL) or joint angles (rad), for which a
/// million is already no body; a wider window only overflows its grid.
inline constexpr double kMaxWindow = 1e6;

/// The most elements a backbone's `body.elements` may have: converged studies need 64 to 256
/// (docs/mechanics.md "Quadrature of the trunk"); more only makes a gait take minutes. The
/// convergence diagnostic's refined model (refined_model) may have twice as many.
inline constexpr int kMaxElements = 4096;

/// Builds a model from a TOML document. Every error is an InputError naming the key path and
/// line; unknown keys are errors. Records every value used, defaults included, in
/// `document.resolved()`.
mechanics::Model read_model(io::ConfigDocument& document);

/// Opens MODEL as a file when one exists at that path, else as a preset name; InputError if
/// neither.
io::ConfigDocument open_model_document(const std::string& name_or_path);

/// Opens MODEL and applies the overrides ("key.path=value" each).
io::ConfigDocument open_model_document(const std::string& name_or_path,
                                       const std::vector<std::string>& overrides);

/// Opens, applies the overrides, and reads a model.
mechanics::Model load_model(const std::string& name_or_path,
                            const std::vector<std::string>& overrides,
                            nlohmann::json* resolved_parameters = nullptr);

/// The same model with its backbone's elements doubled (`body.elements`), for the fields'
/// convergence diagnostic; none for a link chain, whose straight links the trunk quadrature
/// integrates exactly (docs/mechanics.md "Convergence diagnostic").
std::optional<mechanics::Model> load_refined_model(const std::string& name_or_path,
                                                   const std::vector<std::string>& overrides,
                                                   const mechanics::Model& model);

/// load_refined_model for a model read from `document` (freshly opened, its overrides applied:
/// the model's text, a preset's or a file's): the override body.elements=2N, then read_model.
std::optional<mechanics::Model> refined_model(io::ConfigDocument document,
                                              const mechanics::Model& model);

}  // namespace undulate::mechanics_io
