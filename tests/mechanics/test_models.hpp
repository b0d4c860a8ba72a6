#pragma once

#include <string>

#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics::testing {

/// A preset with overrides, e.g. preset("purcell-viscous", {"substrate.drag_ratio=1"}).
inline Model preset(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return mechanics_io::load_model(name, overrides);
}

using mechanics_io::parse_gait;

}  // namespace undulate::mechanics::testing
