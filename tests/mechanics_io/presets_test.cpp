// The typed preset factories build the models that `undulate presets show` prints.
#include "undulate/mechanics_io/presets.hpp"

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/io/config.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

using mechanics::Model;
using ::testing::HasSubstr;

// The model read from a preset's printed TOML, as a user editing `presets show` output would.
Model from_printed(const std::string& name) {
  std::string toml;
  for (const auto& preset : model_presets()) {
    if (preset.name == name) toml = preset.toml;
  }
  EXPECT_FALSE(toml.empty()) << "no preset " << name;
  io::ConfigDocument document = io::ConfigDocument::parse(toml, name + ".toml");
  return read_model(document);
}

// Same description and the same connection, bit for bit, at a few shapes.
void expect_same(const Model& a, const Model& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.shape_unit, b.shape_unit);
  EXPECT_EQ(a.is_linear(), b.is_linear());
  EXPECT_EQ(a.field.r1, b.field.r1);
  EXPECT_EQ(a.field.r2, b.field.r2);
  EXPECT_EQ(a.field.points, b.field.points);
  EXPECT_EQ(a.limbs.legs.size(), b.limbs.legs.size());
  const double scale = a.shape_unit == "rad" ? 0.5 : 3.0;
  for (const Eigen::Vector2d& r : {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-0.7, 0.4)}) {
    mechanics::MechanicsWorkspace wa, wb;
    const Eigen::VectorXd shape = scale * r;
    EXPECT_EQ(mechanics::local_connection(a, shape, wa, nullptr, 0.25),
              mechanics::local_connection(b, shape, wb, nullptr, 0.25))
        << a.name;
  }
}

TEST(Presets, EveryPresetByNameIsItsPrintedToml) {
  for (const auto& preset : model_presets())
    expect_same(preset_model(preset.name), from_printed(preset.name));
}

TEST(Presets, TypedFactoriesAreTheNamedPresets) {
  expect_same(presets::purcell(), from_printed("purcell-viscous"));
  expect_same(presets::serpenoid(presets::SerpenoidLaw::viscous),
              from_printed("serpenoid-viscous"));
  expect_same(presets::serpenoid(presets::SerpenoidLaw::coulomb),
              from_printed("serpenoid-coulomb"));
  expect_same(presets::serpenoid(presets::SerpenoidLaw::granular),
              from_printed("serpenoid-granular"));
  expect_same(presets::lizard(), from_printed("lizard-kadwa"));
  expect_same(presets::lizard(presets::Girdles::fore), from_printed("lizard-fore-only"));
  expect_same(presets::lizard(presets::Girdles::hind), from_printed("lizard-hind-only"));
  expect_same(presets::lizard(presets::Girdles::both, 0.05), from_printed("lizard-short"));
  expect_same(presets::lizard(presets::Girdles::both, 0.30), from_printed("lizard-long"));
  expect_same(presets::robot(true), from_printed("robot-belly"));
  expect_same(presets::robot(false), from_printed("robot-nobelly"));
}

TEST(Presets, OtherLegLengthsAndOverridesAndErrors) {
  const Model custom = presets::lizard(presets::Girdles::both, 0.23);
  EXPECT_EQ(custom.name, "lizard");
  EXPECT_EQ(custom.limbs.legs.size(), 4u);
  expect_same(custom, preset_model("lizard-kadwa", {"name=\"lizard\"", "limbs.length=0.23"}));
  EXPECT_THROW(presets::lizard(presets::Girdles::both, 0.0), std::invalid_argument);
  nlohmann::json resolved;
  const Model stiff = preset_model("purcell-viscous", {"substrate.drag_ratio=3"}, &resolved);
  EXPECT_EQ(resolved["substrate"]["drag_ratio"], 3.0);
  EXPECT_FALSE(stiff.name.empty());
  try {
    preset_model("no-such-model");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no-such-model: no such preset (presets: purcell-viscous"));
  }
}

}  // namespace
}  // namespace undulate::mechanics_io
