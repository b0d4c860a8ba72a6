#include "undulate/mechanics/rft.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

TEST(Rft, ScienceCheckValues) {
  EXPECT_NEAR(rft_alpha_z(rft_generic(), 0.0, kHalfPi), 1.000, 1e-12);
  EXPECT_NEAR(rft_alpha_z(rft_poppy_loose(), 0.0, kHalfPi), 0.254, 1e-12);
  EXPECT_NEAR(rft_alpha_x(rft_poppy_loose(), kHalfPi, 0.0), 0.083, 1e-12);
}

TEST(Rft, GenericScalesWithZetaAndCTermsMultiplyCosines) {
  EXPECT_NEAR(rft_alpha_z(rft_generic(0.3), 0.0, kHalfPi), 0.3, 1e-12);
  // β = 0, γ = 0: α_x = C11 + C01 + C₋11 (cosines), the D10 sine term vanishes.
  const auto c = rft_poppy_close();
  EXPECT_NEAR(rft_alpha_x(c, 0.0, 0.0), c.c11 + c.c01 + c.cm11, 1e-15);
  EXPECT_NEAR(rft_alpha_x(c, std::numbers::pi / 4, -kHalfPi), c.c11 - c.cm11 + c.d10, 1e-15);
}

TEST(Rft, UnknownMediumIsAnInputError) {
  EXPECT_THROW(rft_medium("sand"), InputError);
  EXPECT_NEAR(rft_medium("poppy-loose").a00, 0.051, 0);
}

}  // namespace
}  // namespace undulate::mechanics
