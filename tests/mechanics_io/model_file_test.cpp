#include "undulate/mechanics_io/model_file.hpp"

#include "undulate/mechanics_io/presets.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::mechanics_io {

using mechanics::Model;
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& toml) {
  try {
    auto doc = io::ConfigDocument::parse(toml, "m.toml");
    read_model(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Model, EveryPresetParsesAndRoundTripsThroughItsToml) {
  for (const auto& preset : model_presets()) {
    auto doc = io::ConfigDocument::parse(preset.toml, preset.name);
    const Model model = read_model(doc);
    EXPECT_EQ(model.name, preset.name);
    EXPECT_EQ(model.body.shape_dim(), 2);
  }
}

TEST(Model, BadModelsNameTheKeyAndReason) {
  EXPECT_EQ(error_of("[body]\nkind = \"chain\"\nlengths = [1, -1, 1]\n"),
            "m.toml:3: body.lengths: [1] must be > 0, got -1");
  EXPECT_EQ(error_of("[substrate]\ndrag_ratio = 0\n"),
            "m.toml:2: substrate.drag_ratio: must be > 0, got 0");
  EXPECT_EQ(error_of("[body]\nmodes = []\n"), "m.toml:2: body.modes: the curvature basis is empty");
  EXPECT_EQ(error_of("[field]\npoints = 1\n"),
            "m.toml:2: field.points: must be >= 2 and <= 2001, got 1");
  EXPECT_EQ(error_of("[body]\nelemnts = 3\n"), "m.toml:2: body.elemnts: unknown key");
  EXPECT_EQ(error_of("[body]\nkind = \"chain\"\nlinks = 3\nlengths = [1, 1]\n"),
            "m.toml:4: body.lengths: has 2 entries for 3 links");
  EXPECT_THAT(error_of("[substrate]\nlaw = \"mud\"\n"), HasSubstr("substrate.law: unknown value"));
}

TEST(Model, OpenByPresetNameOrFileAndRecordResolvedParameters) {
  nlohmann::json resolved;
  const Model model = load_model("serpenoid-granular", {"body.elements=32"}, &resolved);
  EXPECT_EQ(model.body.point_count(), 32);
  EXPECT_EQ(resolved["body"]["elements"], 32);
  EXPECT_EQ(resolved["substrate"]["c_s"], 0.51);
  EXPECT_EQ(resolved["solver"]["regulariser"], 1e-3);
  EXPECT_THROW(load_model("no-such-model", {}), InputError);
}

}  // namespace
}  // namespace undulate::mechanics_io
