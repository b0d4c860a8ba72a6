#pragma once

#include <string>
#include <vector>

namespace undulate::mechanics_io {

/// A built-in model: `undulate presets show NAME` prints `toml` (schema: docs/model-files.md).
struct Preset {
  std::string name;
  std::string description;
  std::string toml;
};
const std::vector<Preset>& model_presets();

}  // namespace undulate::mechanics_io
