#include "undulate/mechanics_io/presets.hpp"

#include <cmath>
#include <stdexcept>

#include "undulate/core/error.hpp"
#include "undulate/io/config.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

const char* kPurcell =
    R"(# Purcell's three-link swimmer in a viscous fluid (docs/mechanics.md, Validation): equal links of 1/3 BL,
# drag ratio k = 2, body frame at the middle link. Shape r = (α₁, α₂), joint angles in rad.
name = "purcell-viscous"

[body]
kind = "chain"
links = 3
lengths = [1.0, 1.0, 1.0]
points_per_link = 2
frame = "link-centre"
frame_link = 2

[substrate]
law = "viscous"
drag_ratio = 2.0

[field]
r1 = [-2.0, 2.0]
r2 = [-2.0, 2.0]
points = 51
)";

std::string serpenoid(const std::string& name, const std::string& law_block) {
  return "# Continuous serpenoid body, kappa(s) = w1 sin(2 pi xi s) + w2 cos(2 pi xi s) (paper eq. "
         "1),\n"
         "# xi = 1 wave per BL, 64 elements, body frame com-mean. Shape r = (w1, w2) in 1/BL.\n"
         "# Force laws and their coefficients: docs/mechanics.md \"Force laws\".\n"
         "name = \"" +
         name +
         "\"\n\n"
         "[body]\nkind = \"backbone\"\nelements = 64\nspatial_frequency = 1.0\nframe = "
         "\"com-mean\"\n\n"
         "[substrate]\n" +
         law_block + "\n[field]\nr1 = [-8.0, 8.0]\nr2 = [-8.0, 8.0]\npoints = 51\n";
}

// The paper's short-limbed lizard (Fig. 4c; docs/mechanics.md "Limbs"): the serpenoid-granular
// body with xi = 0.65, legs at both girdles, girdle-phase contact. `girdles` and `length` vary.
std::string lizard(const std::string& name, const std::string& summary, const std::string& girdles,
                   double length) {
  const std::string l = io::format_double(length);
  return "# " + summary +
         "\n"
         "# B. kadwa / B. taylori (paper Fig. 4c): xi = 0.65 waves per BL (lambda = 1.5 BL, paper\n"
         "# Fig. 3b), lateral limb length l = " +
         l +
         " BL, limbs carrying gamma = 0.17 of the weight (the\n"
         "# paper's 17 % limb share), granular substrate, girdle-phase contact (a foot is down\n"
         "# for the half cycle after its girdle is maximally convex toward it). Shape r = (w1, "
         "w2)\n"
         "# in 1/BL; clockwise loops are head-to-tail waves. See docs/mechanics.md \"Limbs\".\n"
         "name = \"" +
         name +
         "\"\n\n"
         "[body]\nkind = \"backbone\"\nelements = 64\nspatial_frequency = 0.65\nframe = "
         "\"com-mean\"\n\n"
         "[substrate]\nlaw = \"granular\"\nc_s = 0.51\nc_f = 0.28\ngamma0 = 4.06\n\n"
         "[limbs]\ngirdles = \"" +
         girdles + "\"\ngamma = 0.17\nlength = " + l +
         "\ncontact = \"girdle-phase\"\ncontact_width = 0.5\nbelly_width = 0.1\n\n"
         "[limbs.foot]\nlaw = \"isotropic\"\n\n"
         "[field]\nr1 = [-8.0, 8.0]\nr2 = [-8.0, 8.0]\npoints = 51\n";
}

// The paper's robot (Figs. 7-8; docs/mechanics.md "Limbs"): three links, joints alpha1 (upper
// back) and alpha2 (lower back), legs at the middle of the front and rear links, half-plane
// contact, on a granular medium (poppy seeds in the paper). `gamma` is the legs' weight share:
// 1 without belly plates (the trunk touches nothing).
std::string robot(const std::string& name, const std::string& summary, double gamma) {
  return "# " + summary +
         "\n"
         "# Three equal links (the three-link swimmer of paper Fig. 7a; the robot's segment\n"
         "# lengths are not given), joints alpha1 (upper back) and alpha2 (lower back) in rad,\n"
         "# fore legs at the middle of the front link and hind legs at the middle of the rear\n"
         "# link, lateral length 0.2 BL (a choice), half-plane contact (FL and HR down where\n"
         "# alpha1 > alpha2, FR and HL where alpha2 > alpha1), granular substrate, the legs\n"
         "# carrying gamma of the weight and the belly plates under the links the rest.\n"
         "# Shapes where links overlap are marked in field.csv (collision). Gaits and sweeps\n"
         "# integrate the law along each link (split segments) like fields: two points per\n"
         "# link miss the granular belly's displacement by up to 40 %. See\n"
         "# docs/mechanics.md \"Limbs\".\n"
         "name = \"" +
         name +
         "\"\n\n"
         "[body]\nkind = \"chain\"\nlinks = 3\nlengths = [1.0, 1.0, 1.0]\npoints_per_link = 2\n"
         "contact_quadrature = \"split-segments\"\nframe = \"link-centre\"\nframe_link = 2\n\n"
         "[substrate]\nlaw = \"granular\"\nc_s = 0.51\nc_f = 0.28\ngamma0 = 4.06\n\n"
         "[limbs]\ngirdles = \"both\"\ngamma = " +
         io::format_double(gamma) +
         "\nlength = 0.2\ncontact = \"half-plane\"\ncontact_width = 0.1\nbelly_width = 0.1\n"
         "fore_link = 1\nhind_link = 3\ngirdle_position = 0.5\nhalf_plane_sign = 1.0\n\n"
         "[limbs.foot]\nlaw = \"isotropic\"\n\n"
         "[field]\nr1 = [-1.5708, 1.5708]\nr2 = [-1.5708, 1.5708]\npoints = 51\n";
}

// The lizard presets by their legs.
struct LizardPreset {
  const char* name;
  const char* summary;
  presets::Girdles girdles;
  double length;
};
constexpr LizardPreset kLizards[] = {
    {"lizard-kadwa", "Short-limbed, elongate lizard with four legs.", presets::Girdles::both, 0.17},
    {"lizard-fore-only", "Hypothetical lizard with fore legs only (paper Fig. 4c, middle).",
     presets::Girdles::fore, 0.17},
    {"lizard-hind-only", "Hypothetical lizard with hind legs only (paper Fig. 4c, right).",
     presets::Girdles::hind, 0.17},
    {"lizard-short", "Lizard with short legs (paper Fig. 5c.1).", presets::Girdles::both, 0.05},
    {"lizard-long", "Lizard with long legs (paper Fig. 5c.3).", presets::Girdles::both, 0.30},
};

const char* girdles_key(presets::Girdles girdles) {
  return girdles == presets::Girdles::both   ? "both"
         : girdles == presets::Girdles::fore ? "fore"
                                             : "hind";
}

std::string lizard(const LizardPreset& p) {
  return lizard(p.name, p.summary, girdles_key(p.girdles), p.length);
}

mechanics::Model read_text(const std::string& toml, const std::string& name) {
  io::ConfigDocument document = io::ConfigDocument::parse(toml, "preset " + name);
  return read_model(document);
}

}  // namespace

const std::vector<Preset>& model_presets() {
  static const std::vector<Preset> presets = {
      {"purcell-viscous",
       "three-link Purcell swimmer, viscous drag k = 2 (docs/mechanics.md, Validation)", kPurcell},
      {"serpenoid-viscous", "serpenoid body (xi = 1, 64 elements), viscous drag k = 2",
       serpenoid("serpenoid-viscous", "law = \"viscous\"\ndrag_ratio = 2.0\n")},
      {"serpenoid-coulomb",
       "serpenoid body, anisotropic Coulomb friction (mu_t 2, mu_f 1, mu_b 1.5)",
       serpenoid("serpenoid-coulomb", "law = \"coulomb\"\nmu_t = 2.0\nmu_f = 1.0\nmu_b = 1.5\n")},
      {"serpenoid-granular",
       "serpenoid body, granular resistive force (C_S 0.51, C_F 0.28, gamma0 4.06)",
       serpenoid("serpenoid-granular",
                 "law = \"granular\"\nc_s = 0.51\nc_f = 0.28\ngamma0 = 4.06\n")},
      {"lizard-kadwa",
       "short-limbed lizard: serpenoid-granular body, xi 0.65, four legs l 0.17, gamma 0.17",
       lizard(kLizards[0])},
      {"lizard-fore-only", "lizard-kadwa with the fore legs only", lizard(kLizards[1])},
      {"lizard-hind-only", "lizard-kadwa with the hind legs only", lizard(kLizards[2])},
      {"lizard-short", "lizard-kadwa with short legs, l 0.05 (paper Fig. 5c.1)",
       lizard(kLizards[3])},
      {"lizard-long", "lizard-kadwa with long legs, l 0.30 (paper Fig. 5c.3)", lizard(kLizards[4])},
      {"robot-belly",
       "three-link robot, four legs (half-plane contact), granular belly plates, "
       "gamma 0.5",
       robot("robot-belly", "Limbed robot with belly plates (paper Fig. 7b, 8, with belly thrust).",
             0.5)},
      {"robot-nobelly", "three-link robot, four legs carrying all the weight, no belly plates",
       robot("robot-nobelly",
             "Limbed robot without belly plates (paper Fig. 7b, 8, no belly thrust).", 1.0)},
  };
  return presets;
}

io::ConfigDocument preset_document(std::string_view name) {
  for (const auto& preset : model_presets()) {
    if (preset.name == name) return io::ConfigDocument::parse(preset.toml, "preset " + preset.name);
  }
  std::string names;
  for (const auto& preset : model_presets()) names += (names.empty() ? "" : ", ") + preset.name;
  throw InputError(std::string(name) + ": no such preset (presets: " + names + ")");
}

mechanics::Model preset_model(std::string_view name, const std::vector<std::string>& overrides,
                              nlohmann::json* resolved) {
  io::ConfigDocument document = preset_document(name);
  for (const auto& assignment : overrides) document.set(assignment);
  mechanics::Model model = read_model(document);
  if (resolved != nullptr) *resolved = document.resolved();
  return model;
}

namespace presets {

mechanics::Model purcell() {
  return preset_model("purcell-viscous");
}

mechanics::Model serpenoid(SerpenoidLaw law) {
  return preset_model(law == SerpenoidLaw::viscous   ? "serpenoid-viscous"
                      : law == SerpenoidLaw::coulomb ? "serpenoid-coulomb"
                                                     : "serpenoid-granular");
}

mechanics::Model lizard(Girdles girdles, double limb_length) {
  if (!(std::isfinite(limb_length) && limb_length > 0.0)) {
    throw std::invalid_argument("lizard: limb length " + io::format_double(limb_length) +
                                " BL: must be > 0");
  }
  for (const auto& p : kLizards) {
    if (p.girdles == girdles && p.length == limb_length) return preset_model(p.name);
  }
  const LizardPreset custom{"lizard", "Lizard with legs of a chosen length.", girdles, limb_length};
  return read_text(undulate::mechanics_io::lizard(custom), custom.name);
}

mechanics::Model robot(bool belly_plates) {
  return preset_model(belly_plates ? "robot-belly" : "robot-nobelly");
}

}  // namespace presets
}  // namespace undulate::mechanics_io
