#include "undulate/mechanics/rft.hpp"

#include <cmath>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {

RftCoefficients rft_generic(double scale) {
  RftCoefficients c{0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088};
  for (double* v : {&c.a00, &c.a10, &c.b11, &c.b01, &c.bm11, &c.c11, &c.c01, &c.cm11, &c.d10}) {
    *v *= scale;
  }
  return c;
}

RftCoefficients rft_poppy_loose() {
  return {0.051, 0.047, 0.053, 0.083, 0.020, -0.026, 0.057, 0.0, 0.025};
}

RftCoefficients rft_poppy_close() {
  return {0.094, 0.092, 0.092, 0.151, 0.035, -0.039, 0.086, 0.018, 0.046};
}

RftCoefficients rft_medium(const std::string& name, double scale) {
  if (name == "generic") return rft_generic(scale);
  if (name == "poppy-loose") return rft_poppy_loose();
  if (name == "poppy-close") return rft_poppy_close();
  throw InputError("unknown RFT medium \"" + name +
                   "\" (expected generic, poppy-loose or poppy-close)");
}

double rft_alpha_z(const RftCoefficients& c, double beta, double gamma) {
  return c.a00 + c.a10 * std::cos(2.0 * beta) + c.b11 * std::sin(2.0 * beta + gamma) +
         c.b01 * std::sin(gamma) + c.bm11 * std::sin(-2.0 * beta + gamma);
}

double rft_alpha_x(const RftCoefficients& c, double beta, double gamma) {
  return c.c11 * std::cos(2.0 * beta + gamma) + c.c01 * std::cos(gamma) +
         c.cm11 * std::cos(-2.0 * beta + gamma) + c.d10 * std::sin(2.0 * beta);
}

}  // namespace undulate::mechanics
