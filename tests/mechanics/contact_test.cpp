#include "undulate/mechanics/contact.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "test_models.hpp"
#include "undulate/core/error.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics_io/report.hpp"

namespace undulate::mechanics {
namespace {

using testing::parse_gait;
using testing::preset;

const char* kLawBlocks[] = {
    "law = \"viscous\"\ndrag_ratio = 2.0\n",
    "law = \"coulomb\"\nmu_t = 2.0\nmu_f = 1.0\nmu_b = 1.5\n",
    "law = \"granular\"\nc_s = 0.51\nc_f = 0.28\ngamma0 = 4.06\n",
};

Model model_from(const std::string& toml) {
  auto document = io::ConfigDocument::parse(toml, "test model");
  return mechanics_io::read_model(document);
}

std::string serpenoid_toml(const std::string& law_block, const std::string& limbs_block) {
  return "[body]\nkind = \"backbone\"\nelements = 64\nspatial_frequency = 0.65\n[substrate]\n" +
         law_block + limbs_block;
}

const char* kChainLimbs =
    "[body]\nkind = \"chain\"\nlinks = 3\nlengths = [1.0, 1.0, 1.0]\n"
    "[substrate]\nlaw = \"granular\"\n[limbs]\ngamma = 0.5\nlength = 0.2\ncontact = "
    "\"half-plane\"\ncontact_width = 0.3\n";

void expect_feet_jacobian_matches_finite_differences(const Model& model, const Eigen::Vector2d& r) {
  MechanicsWorkspace ws, plus, minus;
  evaluate_contacts(model, r, std::nullopt, ws);
  const ContactGroup& feet = ws.contacts.groups.at(1);
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d rp = r, rm = r;
    rp(j) += h;
    rm(j) -= h;
    evaluate_contacts(model, rp, std::nullopt, plus);
    evaluate_contacts(model, rm, std::nullopt, minus);
    const Eigen::Matrix2Xd fd =
        (plus.contacts.groups[1].position - minus.contacts.groups[1].position) / (2 * h);
    for (int q = 0; q < feet.size(); ++q) {
      EXPECT_NEAR(feet.position_jacobian(2 * q, j), fd(0, q), 1e-7) << model.name << " foot " << q;
      EXPECT_NEAR(feet.position_jacobian(2 * q + 1, j), fd(1, q), 1e-7);
    }
  }
}

TEST(Limbs, FootPositionJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> d(-6.0, 6.0);
  for (const char* name : {"lizard-kadwa", "lizard-long"}) {
    const Model model = preset(name, {"body.frame=\"material-point\"", "body.frame_s=0.3"});
    expect_feet_jacobian_matches_finite_differences(model, Eigen::Vector2d(d(rng), d(rng)));
    expect_feet_jacobian_matches_finite_differences(preset(name), Eigen::Vector2d(d(rng), d(rng)));
  }
  expect_feet_jacobian_matches_finite_differences(model_from(kChainLimbs),
                                                  Eigen::Vector2d(0.6, -0.4));
}

TEST(Limbs, FeetSitAtTheGirdlesOnTheStraightBody) {
  const Model model = preset("lizard-kadwa");
  MechanicsWorkspace ws;
  evaluate_contacts(model, Eigen::Vector2d::Zero(), std::nullopt, ws);
  const Eigen::Matrix2Xd& feet = ws.contacts.groups[1].position;
  ASSERT_EQ(feet.cols(), 4);
  // FL, FR at the head end (x = +0.5), HL, HR at the tail end; left is +y.
  const double expected[4][2] = {{0.5, 0.17}, {0.5, -0.17}, {-0.5, 0.17}, {-0.5, -0.17}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(feet(0, i), expected[i][0], 1e-12);
    EXPECT_NEAR(feet(1, i), expected[i][1], 1e-12);
  }
}

TEST(Limbs, ZeroWeightShareMovesExactlyLikeTheLimblessBody) {
  const std::string limbs = "[limbs]\ngamma = 0.0\nlength = 0.17\ncontact = \"girdle-phase\"\n";
  const FourierGait gait = parse_gait("ellipse:a=5,sigma=0.6,angle=30,direction=cw");
  GaitOptions options;
  options.integration.steps = 200;
  options.estimate_error = false;
  options.stokes_angular = 24;
  options.stokes_radial = 4;
  for (const char* law : kLawBlocks) {
    const Model limbless = model_from(serpenoid_toml(law, ""));
    const Model limbed = model_from(serpenoid_toml(law, limbs));
    MechanicsWorkspace ws;
    const auto a = gait_displacement(limbless, gait, options, ws);
    const auto b = gait_displacement(limbed, gait, options, ws);
    auto vec = [](const Pose& g) { return Eigen::Vector3d(g.x(), g.y(), g.theta()); };
    const double scale = vec(a.exact).norm();
    ASSERT_GT(scale, 1e-3);
    EXPECT_LE((vec(a.exact) - vec(b.exact)).norm(), 1e-9 * scale) << law;
    EXPECT_LE((vec(a.linear) - vec(b.linear)).norm(), 1e-9 * scale) << law;
    EXPECT_LE((*a.stokes - *b.stokes).norm(), 1e-9 * scale) << law;
  }
}

// Touchdown phases (fractions of a cycle) of each leg along a loop: where c rises through ½.
std::vector<double> touchdowns(const LoopContacts& loop, int leg) {
  std::vector<double> out;
  // The last sample repeats the first (φ = 2π): walk the distinct ones round the cycle.
  const std::size_t n = loop.phase.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double a = loop.contact[i](leg) - 0.5;
    const double b = loop.contact[j](leg) - 0.5;
    if (a < 0.0 && b >= 0.0) {
      const double next = j == 0 ? 2.0 * std::numbers::pi : loop.phase[j];
      const double phi = loop.phase[i] + (next - loop.phase[i]) * a / (a - b);
      out.push_back(phi / (2.0 * std::numbers::pi));
    }
  }
  return out;
}

TEST(Limbs, GirdlePhaseRuleMakesTheHindFootLeadByOneMinusXi) {
  // science.md §2.3: on a clockwise circle the hind foot leads the same-side fore foot by
  // (1 − ξ) mod 1 of a cycle: pace at ξ = 1, lateral sequence at 0.75, trot at 0.5.
  const FourierGait circle = parse_gait("circle:r=5,direction=cw");
  for (const double xi : {0.5, 0.65, 0.75, 1.0}) {
    const Model model = preset("lizard-kadwa", {"body.spatial_frequency=" + std::to_string(xi)});
    MechanicsWorkspace ws;
    const LoopContacts loop = loop_contacts(model, circle, 2000, ws);
    for (const auto& [fore, hind] : {std::pair{0, 2}, std::pair{1, 3}}) {
      const auto f = touchdowns(loop, fore);
      const auto h = touchdowns(loop, hind);
      ASSERT_EQ(f.size(), 1u);
      ASSERT_EQ(h.size(), 1u) << "xi " << xi << " leg " << hind;
      double lead = f[0] - h[0];
      lead -= std::floor(lead);
      double expected = 1.0 - xi;
      expected -= std::floor(expected);
      const double gap = std::abs(lead - expected);
      EXPECT_LT(std::min(gap, 1.0 - gap), 0.01) << "xi " << xi;
    }
    // Each foot is down for half the cycle (duty factor 0.5).
    int down = 0;
    for (std::size_t i = 0; i + 1 < loop.phase.size(); ++i) down += loop.contact[i](0) > 0.5;
    EXPECT_NEAR(down / 2000.0, 0.5, 0.01);
  }
}

TEST(Limbs, GaitLoopCsvCarriesContactColumns) {
  const Model model = preset("lizard-kadwa");
  const auto columns = mechanics_io::loop_columns(model);
  ASSERT_EQ(columns.size(), 8u);
  EXPECT_EQ(columns[3].name, "contact_FL");
  EXPECT_EQ(columns[6].name, "contact_HR");
  EXPECT_EQ(columns[7].name, "tipover");
  const auto rows = mechanics_io::loop_rows(model, parse_gait("circle:r=5,direction=cw"), 10);
  ASSERT_EQ(rows.size(), 11u);
  // Left and right feet of a girdle are complementary.
  for (const auto& row : rows) EXPECT_NEAR(row[3] + row[4], 1.0, 1e-12);
}

double tipover_threshold(const Limbs& base, const BodyState& body, const Eigen::Matrix2Xd& feet,
                         const Eigen::VectorXd& contact) {
  Limbs limbs = base;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    limbs.weight_share = 0.5 * (lo + hi);
    (tips_over(limbs, body, feet, contact) ? hi : lo) = limbs.weight_share;
  }
  return 0.5 * (lo + hi);
}

TEST(Limbs, LateralCoupletTipsOverAboveTheStraightBodyThreshold) {
  // science.md §2.4: γ* = (b/2)/(ℓ + b/2) for FL + HL down on the straight body.
  for (const double length : {0.05, 0.17, 0.30}) {
    const Model model = preset("lizard-kadwa", {"limbs.length=" + std::to_string(length)});
    MechanicsWorkspace ws;
    evaluate_contacts(model, Eigen::Vector2d::Zero(), std::nullopt, ws);
    const Eigen::Matrix2Xd& feet = ws.contacts.groups[1].position;
    const double b = model.limbs.belly_width;
    const Eigen::Vector4d lateral(1.0, 0.0, 1.0, 0.0);
    EXPECT_NEAR(tipover_threshold(model.limbs, ws.body, feet, lateral),
                0.5 * b / (length + 0.5 * b), 1e-6)
        << "length " << length;
    Limbs limbs = model.limbs;
    for (int k = 0; k <= 100; ++k) {
      limbs.weight_share = k / 100.0;
      EXPECT_FALSE(tips_over(limbs, ws.body, feet, Eigen::Vector4d(1.0, 0.0, 0.0, 1.0)))
          << "diagonal couplet tipped at gamma " << limbs.weight_share;
    }
  }
}

TEST(Limbs, WeightIsSharedBetweenStanceFeetAndTrunk) {
  const Model model = preset("lizard-kadwa", {"limbs.gamma=0.3"});
  MechanicsWorkspace ws;
  evaluate_contacts(model, Eigen::Vector2d(3.0, -2.0), std::nullopt, ws);
  EXPECT_NEAR(ws.contacts.groups[1].weight.sum(), 0.3, 1e-12);
  EXPECT_NEAR(ws.contacts.groups[0].weight.sum(), 0.7, 1e-12);
  // Viscous drag stays per length whatever the feet carry.
  const Model viscous = model_from(serpenoid_toml(kLawBlocks[0], "[limbs]\ngamma = 0.3\n"));
  evaluate_contacts(viscous, Eigen::Vector2d(3.0, -2.0), std::nullopt, ws);
  EXPECT_NEAR(ws.contacts.groups[0].weight.sum(), 1.0, 1e-12);
}

TEST(Limbs, ScheduleNeedsThePhaseAndHasNoField) {
  const Model model =
      preset("lizard-kadwa", {"limbs.contact=\"schedule\"", "limbs.contact_width=0.02"});
  FieldGrid grid{{-1, 1}, {-1, 1}, 3, 3};
  EXPECT_THROW(compute_field(model, grid, ConnectionOptions{}), InputError);
  GaitOptions options;
  options.integration.steps = 100;
  options.estimate_error = false;
  MechanicsWorkspace ws;
  const auto d = gait_displacement(model, parse_gait("circle:r=5,direction=cw"), options, ws);
  EXPECT_FALSE(d.stokes.has_value());
  EXPECT_NE(d.stokes_unavailable.find("schedule"), std::string::npos);
  EXPECT_TRUE(std::isfinite(d.exact.x()));
  // Duty factor 0.5 by default, FL touching down at phase 0.
  const LoopContacts loop = loop_contacts(model, parse_gait("circle:r=5,direction=cw"), 400, ws);
  EXPECT_GT(loop.contact[100](0), 0.99);
  EXPECT_LT(loop.contact[300](0), 0.01);
}

TEST(Limbs, TipOverEndsOnAFootThatIsNotFinite) {
  // The Minkowski sum's edge merge advances on every pass, a NaN turn included.
  const Model model = preset("lizard-kadwa");
  MechanicsWorkspace ws;
  evaluate_contacts(model, Eigen::Vector2d(2.0, -3.0), std::nullopt, ws);
  Eigen::Matrix2Xd feet = ws.contacts.groups[1].position;
  feet(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector4d contact(1.0, 1.0, 1.0, 1.0);
  // Before, it pushed the same vertex until memory ran out (std::bad_alloc).
  EXPECT_NO_THROW(static_cast<void>(tips_over(model.limbs, ws.body, feet, contact)));
}

TEST(Limbs, TipOverAgreesWithTheHullOfEveryPairOfLoadPoints) {
  // science.md §2.4 without hulls: the centre of mass c is supported iff it lies in the convex
  // hull of every γ·(stance foot) + (1 − γ)·(corner of a segment's footprint), and c lies
  // outside a hull iff some point p of it has every other on one side of the line c–p.
  const Model model = preset("lizard-kadwa");
  MechanicsWorkspace ws;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> shape(-8.0, 8.0), share(0.05, 0.95);
  int tipped = 0, standing = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Eigen::Vector2d r(shape(random), shape(random));
    evaluate_contacts(model, r, std::nullopt, ws);
    const Eigen::Matrix2Xd& feet = ws.contacts.groups[1].position;
    Eigen::Vector4d contact;
    for (int i = 0; i < 4; ++i) contact(i) = (trial >> i) & 1 ? 1.0 : 0.0;
    Limbs limbs = model.limbs;
    limbs.weight_share = share(random);
    const BodyState& body = ws.body;
    const int segments = static_cast<int>(body.nodes.cols()) - 1;
    std::vector<Eigen::Vector2d> footprint;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double length = 0.0;
    for (int k = 0; k < segments; ++k) {
      const Eigen::Vector2d a = body.nodes.col(k), b = body.nodes.col(k + 1);
      const Eigen::Vector2d t = (a - b).normalized();
      const Eigen::Vector2d n = 0.5 * limbs.belly_width * Eigen::Vector2d(-t.y(), t.x());
      for (const Eigen::Vector2d& end : {a, b}) {
        footprint.push_back(end + n);
        footprint.push_back(end - n);
      }
      centre += 0.5 * (a - b).norm() * (a + b);
      length += (a - b).norm();
    }
    centre /= length;
    std::vector<Eigen::Vector2d> loads;
    const double gamma = contact.sum() > 0.0 ? limbs.weight_share : 0.0;
    for (int i = 0; i < 4; ++i) {
      if (contact(i) < 0.5) continue;
      for (const auto& f : footprint) loads.push_back(gamma * feet.col(i) + (1.0 - gamma) * f);
    }
    if (loads.empty()) loads = footprint;
    bool outside = false;
    for (const auto& p : loads) {
      bool left = true, right = true;
      for (const auto& q : loads) {
        const double side =
            (p - centre).x() * (q - centre).y() - (p - centre).y() * (q - centre).x();
        left = left && side >= 0.0;
        right = right && side <= 0.0;
      }
      if (left || right) {
        outside = true;
        break;
      }
    }
    ASSERT_EQ(tips_over(limbs, body, feet, contact), outside)
        << "trial " << trial << " at r = " << r.transpose() << ", gamma " << limbs.weight_share;
    ++(outside ? tipped : standing);
  }
  EXPECT_GT(tipped, 10);
  EXPECT_GT(standing, 10);
}

TEST(SelfCollision, BoundingCirclesFindExactlyWhatEveryPairFinds) {
  // Random chains of 3 to 80 segments, from nearly straight to tightly coiled, against the test
  // of every non-adjacent pair.
  auto every_pair = [](const Eigen::Matrix2Xd& nodes) {
    auto side = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x()) > 0.0;
    };
    const auto n = nodes.cols() - 1;
    for (Eigen::Index i = 0; i + 2 < n; ++i) {
      for (Eigen::Index j = i + 2; j < n; ++j) {
        const Eigen::Vector2d a = nodes.col(i), b = nodes.col(i + 1);
        const Eigen::Vector2d c = nodes.col(j), d = nodes.col(j + 1);
        if (side(a, b, c) != side(a, b, d) && side(c, d, a) != side(c, d, b)) return true;
      }
    }
    return false;
  };
  std::mt19937 random(7);
  std::uniform_int_distribution<int> segments(3, 80);
  std::uniform_real_distribution<double> length(0.2, 1.0);
  int colliding = 0, clear = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = segments(random);
    std::normal_distribution<double> turn(0.0, (trial % 8 + 1) * 0.15);
    BodyState body;
    body.nodes.resize(2, n + 1);
    body.nodes.col(0).setZero();
    body.heading.resize(n);
    double heading = 0.0;
    for (int k = 0; k < n; ++k) {
      heading += turn(random);
      body.heading(k) = heading;
      body.nodes.col(k + 1) =
          body.nodes.col(k) +
          length(random) * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    }
    const bool expected = every_pair(body.nodes);
    ASSERT_EQ(self_collides(body), expected) << "trial " << trial << ", " << n << " segments";
    ++(expected ? colliding : clear);
  }
  EXPECT_GT(colliding, 500);
  EXPECT_GT(clear, 500);
}

}  // namespace
}  // namespace undulate::mechanics
