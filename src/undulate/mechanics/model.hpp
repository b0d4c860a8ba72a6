#pragma once

#include <array>
#include <string>
#include <vector>

#include "undulate/io/config.hpp"
#include "undulate/mechanics/body.hpp"
#include "undulate/mechanics/force_law.hpp"
#include "undulate/mechanics/solver.hpp"

namespace undulate::mechanics {

/// Default shape-space window of a model, used by `undulate field` unless overridden.
struct FieldWindow {
  std::array<double, 2> r1{-1.0, 1.0};
  std::array<double, 2> r2{-1.0, 1.0};
  int points = 51;
};

/// A locomotor model: a body, the substrate's force law on its contact points and solver settings.
/// Contact weights are the points' body length (uniform load, total weight 1).
struct Model {
  std::string name;
  Body body;
  ForceLaw law;
  SolverOptions solver;
  FieldWindow field;
  /// Unit of the shape coordinates: "rad" (joint angles) or "1/BL" (curvature amplitudes).
  std::string shape_unit;
};

/// Builds a model from a TOML document (schema in docs/model-files.md). Every error is an
/// InputError naming the key path and line; unknown keys are errors. Records every value used,
/// defaults included, in `document.resolved()`.
Model read_model(io::ConfigDocument& document);

/// A built-in model: `undulate presets show NAME` prints `toml`.
struct Preset {
  std::string name;
  std::string description;
  std::string toml;
};
const std::vector<Preset>& model_presets();

/// Opens MODEL as a file when one exists at that path, else as a preset name; InputError if
/// neither.
io::ConfigDocument open_model_document(const std::string& name_or_path);

/// Opens, applies `--set` overrides, and reads a model.
Model load_model(const std::string& name_or_path, const std::vector<std::string>& overrides,
                 nlohmann::json* resolved_parameters = nullptr);

}  // namespace undulate::mechanics
