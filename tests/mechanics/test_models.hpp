#pragma once

#include <string>

#include "undulate/mechanics/model.hpp"

namespace undulate::mechanics::testing {

/// A preset with overrides, e.g. preset("purcell-viscous", {"substrate.drag_ratio=1"}).
inline Model preset(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return load_model(name, overrides);
}

}  // namespace undulate::mechanics::testing
