#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "undulate/io/config.hpp"
#include "undulate/mechanics/model.hpp"

namespace undulate::mechanics_io {

/// A built-in model: `undulate presets show NAME` prints `toml` (schema: docs/model-files.md).
struct Preset {
  std::string name;
  std::string description;
  std::string toml;
};
const std::vector<Preset>& model_presets();

/// A built-in model's document (source "preset NAME"), for overrides and read_model; never reads
/// a file of that name. InputError listing the presets for an unknown name.
io::ConfigDocument preset_document(std::string_view name);

/// A built-in model by name, with `key=value` overrides (the model file's keys) applied; the full
/// resolved parameters in `resolved` when given. Never reads a file of that name. InputError
/// listing the presets for an unknown name, or naming the key of a bad override.
mechanics::Model preset_model(std::string_view name, const std::vector<std::string>& overrides = {},
                              nlohmann::json* resolved = nullptr);

/// Typed factories of the preset families. Each model is the one its TOML describes (the TOML
/// that `undulate presets show` prints is the single description; these read it).
namespace presets {

/// Purcell's three-link swimmer, viscous drag ratio 2 ("purcell-viscous").
mechanics::Model purcell();

/// Substrates of the serpenoid body.
enum class SerpenoidLaw { viscous, coulomb, granular };
/// The serpenoid body (ξ = 1, 64 elements) on `law` with the presets' coefficients
/// ("serpenoid-viscous", "serpenoid-coulomb", "serpenoid-granular").
mechanics::Model serpenoid(SerpenoidLaw law);

/// Which girdles carry legs.
enum class Girdles { both, fore, hind };
/// The short-limbed lizard (serpenoid-granular body, ξ = 0.65, legs carrying 17 % of the weight)
/// with legs at `girdles` of lateral length `limb_length` BL (> 0): "lizard-kadwa" by default,
/// "lizard-fore-only", "lizard-hind-only", "lizard-short" (0.05), "lizard-long" (0.30), or a
/// model named "lizard" for other lengths. std::invalid_argument for a length that is not > 0.
mechanics::Model lizard(Girdles girdles = Girdles::both, double limb_length = 0.17);

/// The three-link robot with four legs: with granular belly plates, the legs carrying half the
/// weight ("robot-belly"), or without, the legs carrying all of it ("robot-nobelly").
mechanics::Model robot(bool belly_plates);

}  // namespace presets
}  // namespace undulate::mechanics_io
