#include "undulate/mechanics_io/model_file.hpp"

#include "undulate/mechanics_io/presets.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics_io/report.hpp"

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
  // A window whose grid overflows; with the minimum-perturbation frame, computed on the window as
  // the model is read, it had aborted the process (an exception out of a parallel loop).
  EXPECT_EQ(error_of("[field]\nr1 = [-1e308, 1e308]\n"),
            "m.toml:2: field.r1: expected a window within [-1e6, 1e6]");
  EXPECT_THROW(
      load_model("purcell-viscous", {"body.frame=minimum-perturbation", "field.r2=[-2e6, 2e6]"}),
      InputError);
  try {
    load_model("/", {});
    ADD_FAILURE() << "a folder was read as a model";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/: not a regular file"));
  }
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

std::string load_error(const std::string& name, const std::vector<std::string>& overrides) {
  try {
    load_model(name, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Model, SwitchingTheLawWithSetDropsTheOldLawsCoefficients) {
  // The preset's granular c_s, c_f, gamma0 are dropped; Coulomb's defaults (or overridden values)
  // apply, and the resolved parameters hold the new law's keys only.
  nlohmann::json resolved;
  const Model coulomb = load_model("robot-belly", {"substrate.law=coulomb"}, &resolved);
  ASSERT_TRUE(std::holds_alternative<mechanics::CoulombLaw>(coulomb.law));
  EXPECT_EQ(std::get<mechanics::CoulombLaw>(coulomb.law).mu_t, 2.0);
  EXPECT_EQ(resolved["substrate"]["mu_b"], 1.5);
  EXPECT_FALSE(resolved["substrate"].contains("c_f"));
  const Model set = load_model("serpenoid-granular", {"substrate.law=coulomb", "substrate.mu_t=3"});
  EXPECT_EQ(std::get<mechanics::CoulombLaw>(set.law).mu_t, 3.0);
  const Model viscous = load_model("lizard-kadwa", {"substrate.law=viscous"});
  EXPECT_TRUE(std::holds_alternative<mechanics::ViscousLaw>(viscous.law));
  // An old-law key set explicitly, or written in a file beside another law, stays an error,
  // and the message says how to switch.
  EXPECT_EQ(load_error("serpenoid-granular", {"substrate.law=coulomb", "substrate.c_f=0.3"}),
            "override substrate.c_f=0.3: substrate.c_f: is a coefficient of the granular law, not "
            "of coulomb (to switch laws, an override substrate.law=coulomb drops the other law's "
            "coefficients)");
  const std::string in_file = error_of("[substrate]\nlaw = \"coulomb\"\nc_f = 0.28\n");
  EXPECT_THAT(in_file, HasSubstr("m.toml:3: substrate.c_f: is a coefficient of the granular law"));
  EXPECT_EQ(in_file.find("--"), std::string::npos) << in_file;
}

// body.modes given by an override on a preset whose body has spatial_frequency: the override is
// blamed, naming the preset's key and line (it had been "preset …:9: body.spatial_frequency:
// unknown key", blaming the preset; probe finding).
TEST(Model, ABasisOverrideConflictingWithTheModelsNamesBoth) {
  const std::string basis =
      ": a backbone's curvature basis is body.modes or body.spatial_frequency, not both";
  EXPECT_THAT(load_error("serpenoid-viscous", {"body.modes=[{kind=\"sin\"}, {kind=\"cos\"}]"}),
              HasSubstr("override body.modes=[{kind=\"sin\"}, {kind=\"cos\"}]: body.modes: "
                        "conflicts with the model's body.spatial_frequency (preset "
                        "serpenoid-viscous:9)" +
                        basis));
  EXPECT_THAT(load_error("serpenoid-viscous", {"body.modes=2"}),
              HasSubstr("override body.modes=2: body.modes: conflicts with the model's "
                        "body.spatial_frequency (preset serpenoid-viscous:9)"));
  // The other way round: a file with modes, spatial_frequency overridden.
  const std::string path = ::testing::TempDir() + "/modes.toml";
  {
    std::ofstream out(path);
    out << "[body]\nmodes = [{kind = \"sin\"}, {kind = \"cos\"}]\n";
  }
  EXPECT_THAT(load_error(path, {"body.spatial_frequency=2"}),
              HasSubstr("override body.spatial_frequency=2: body.spatial_frequency: conflicts "
                        "with the model's body.modes (" +
                        path + ":2)"));
  // Both in one file: neither is an override.
  EXPECT_EQ(error_of("[body]\nspatial_frequency = 1.0\nmodes = [{kind = \"sin\"}]\n"),
            "m.toml:3: body.modes: conflicts with body.spatial_frequency" + basis);
  // An override replacing the preset's own basis key is fine.
  EXPECT_EQ(load_model("serpenoid-viscous", {"body.spatial_frequency=0.65"}).body.modes().size(),
            2u);
}

// body.elements is bounded by kMaxElements (4096; converged studies need 64 to 256), which a gait
// of 100000 elements had taken minutes to find out; the diagnostic's refinement may double it.
TEST(Model, ElementsBeyondTheBoundAreRefused) {
  EXPECT_EQ(kMaxElements, 4096);
  EXPECT_EQ(load_error("serpenoid-viscous", {"body.elements=4097"}),
            "override body.elements=4097: body.elements: must be >= 2 and <= 4096, got 4097");
  // Beyond an int too: the message gives the model's bounds, not the integer type's.
  EXPECT_EQ(load_error("serpenoid-viscous", {"body.elements=10000000000"}),
            "override body.elements=10000000000: body.elements: must be >= 2 and <= 4096, got "
            "10000000000");
  EXPECT_THAT(error_of("[body]\nelements = 100000\n"),
              HasSubstr("m.toml:2: body.elements: must be >= 2 and <= 4096"));
  EXPECT_THAT(error_of("[body]\nelements = 1\n"),
              HasSubstr("m.toml:2: body.elements: must be >= 2 and <= 4096"));
  const std::vector<std::string> keys = {"body.elements=4096"};
  const Model largest = load_model("serpenoid-viscous", keys);
  EXPECT_EQ(largest.body.segment_count(), 4096);
  const auto refined = load_refined_model("serpenoid-viscous", keys, largest);
  ASSERT_TRUE(refined.has_value());
  EXPECT_EQ(refined->body.segment_count(), 8192);
}

}  // namespace
}  // namespace undulate::mechanics_io

namespace undulate::mechanics_io {
namespace {

// Issue 14's convergence diagnostic: a backbone refined to twice its elements, a chain not at all;
// the default granular field is within the 2 % tolerance, a 16-element one is not.
TEST(ModelFile, RefinedModelsGiveTheFieldsDiscretisationError) {
  const mechanics::Model model = load_model("serpenoid-granular", {});
  const auto refined = load_refined_model("serpenoid-granular", {}, model);
  ASSERT_TRUE(refined.has_value());
  EXPECT_EQ(refined->body.segment_count(), 2 * model.body.segment_count());
  EXPECT_FALSE(load_refined_model("robot-belly", {}, load_model("robot-belly", {})).has_value());
  const mechanics::FieldGrid grid{model.field.r1, model.field.r2, 41, 41};
  const mechanics::DiscretisationError fine =
      mechanics::discretisation_error(model, *refined, grid);
  EXPECT_EQ(fine.points, 36);
  EXPECT_EQ(fine.refined_elements, 128);
  EXPECT_LT(fine.height.maxCoeff(), kDiscretisationTolerance);
  const std::vector<std::string> coarse_keys = {"body.elements=16"};
  const mechanics::Model coarse = load_model("serpenoid-granular", coarse_keys);
  const mechanics::DiscretisationError rough = mechanics::discretisation_error(
      coarse, *load_refined_model("serpenoid-granular", coarse_keys, coarse), grid);
  EXPECT_GT(rough.height.maxCoeff(), kDiscretisationTolerance);
  EXPECT_GT(rough.height.maxCoeff(), 4.0 * fine.height.maxCoeff());
}

// Python's field diagnostic refines a model from its own document (its text, preset or file).
TEST(ModelFile, RefinedModelFromADocumentIsTheLoadedRefinement) {
  const std::vector<std::string> keys = {"body.elements=16"};
  const Model model = load_model("serpenoid-granular", keys);
  io::ConfigDocument document = preset_document("serpenoid-granular");
  for (const auto& key : keys) document.set(key);
  const auto from_document = refined_model(std::move(document), model);
  const auto loaded = load_refined_model("serpenoid-granular", keys, model);
  ASSERT_TRUE(from_document.has_value() && loaded.has_value());
  EXPECT_EQ(from_document->body.segment_count(), 32);
  const Eigen::Vector2d r(2.0, -1.0);
  mechanics::MechanicsWorkspace workspace;
  EXPECT_EQ(mechanics::local_connection(*from_document, r, workspace),
            mechanics::local_connection(*loaded, r, workspace));
  EXPECT_FALSE(refined_model(preset_document("robot-belly"), load_model("robot-belly", {})));
  EXPECT_THROW(preset_document("no-such-preset"), InputError);
}

}  // namespace
}  // namespace undulate::mechanics_io
