// The numbers docs/claims.md reports for the paper's claims C2 to C5, recomputed on the same
// models (scripts/claims_limbs.sh and scripts/claims_robot.sh compute the full tables).
#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics/hodge.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

using mechanics::GaitDisplacement;

GaitDisplacement displacement(const std::string& name, const std::vector<std::string>& overrides,
                              const std::string& gait, int steps) {
  const auto model = load_model(name, overrides);
  mechanics::GaitOptions options;
  options.integration.steps = steps;
  options.estimate_error = false;
  options.stokes_radial = 2;
  options.stokes_angular = 8;
  mechanics::MechanicsWorkspace workspace;
  return mechanics::gait_displacement(model, parse_gait(gait), options, workspace);
}

GaitDisplacement run(const std::vector<std::string>& overrides, const std::string& gait) {
  return displacement("lizard-kadwa", overrides, gait, 200);
}

GaitDisplacement c3(double xi, double length, double gamma) {
  return run({"body.spatial_frequency=" + std::to_string(xi),
              "limbs.length=" + std::to_string(length), "limbs.gamma=" + std::to_string(gamma)},
             "circle:r=5,direction=cw");
}

TEST(Claims, C3SpeedAgainstWeightShare) {
  // Short limbs: the pace is fastest at γ = 0 and slows as the limbs take weight.
  const auto pace0 = c3(1.0, 0.05, 0.0);
  const auto pace2 = c3(1.0, 0.05, 0.2);
  EXPECT_NEAR(pace0.exact.x(), 0.2734, 1e-3);
  EXPECT_NEAR(pace2.exact.x(), 0.2441, 1e-3);
  // Intermediate limbs: the lateral sequence is best upright at γ = 0.4, tips over from 0.45.
  const auto ls40 = c3(0.75, 0.17, 0.40);
  EXPECT_NEAR(ls40.exact.x(), 0.4343, 1e-3);
  EXPECT_EQ(ls40.tipover_fraction, 0.0);
  EXPECT_GT(c3(0.75, 0.17, 0.45).tipover_fraction, 0.0);
  // Long limbs: the trot has an interior optimum near γ = 0.65, tipped over; upright at 0.25.
  const auto trot0 = c3(0.5, 0.30, 0.0);
  const auto trot25 = c3(0.5, 0.30, 0.25);
  const auto trot65 = c3(0.5, 0.30, 0.65);
  EXPECT_NEAR(trot0.exact.x(), 0.3351, 1e-3);
  EXPECT_NEAR(trot25.exact.x(), 0.4624, 1e-3);
  EXPECT_NEAR(trot65.exact.x(), 0.6076, 1e-3);
  EXPECT_EQ(trot25.tipover_fraction, 0.0);
  EXPECT_GT(trot65.tipover_fraction, 0.0);
  EXPECT_LT(c3(0.5, 0.30, 1.0).exact.x(), trot0.exact.x());
}

TEST(Claims, C2BestEllipseIsTheCircleNotSigmaOneHalf) {
  // At amplitude 6, each at its best orientation (docs/claims.md): σ = 1 beats σ = 0.5.
  const double circle = run({}, "ellipse:a=6,sigma=1,angle=75,direction=cw").exact.x();
  const double half = run({}, "ellipse:a=6,sigma=0.5,angle=135,direction=cw").exact.x();
  EXPECT_NEAR(circle, 0.4976, 1e-3);
  EXPECT_NEAR(half, 0.2899, 1e-3);
}

// Share of ∫|H_x(model) − H_x(limbless)| over |w| ≤ 6 within 1/BL of the line n·w = 0, and the
// share of the disk's grid points in that band.
std::pair<double, double> band_share(const mechanics::Field& model,
                                     const mechanics::Field& limbless, const Eigen::Vector2d& n) {
  double total = 0.0, near = 0.0;
  int points = 0, in_band = 0;
  for (std::size_t k = 0; k < model.points.size(); ++k) {
    const Eigen::Vector2d w = model.points[k].shape;
    if (w.norm() > 6.0) continue;
    const double d =
        std::abs(model.points[k].height.total.x() - limbless.points[k].height.total.x());
    const bool band = std::abs(n.dot(w)) < 1.0;
    total += d;
    near += band ? d : 0.0;
    ++points;
    in_band += band ? 1 : 0;
  }
  return {near / total, static_cast<double>(in_band) / points};
}

TEST(Claims, C2ForePairMakesAStripeAlongItsSwitchLineTheHindPairDoesNot) {
  const mechanics::FieldGrid grid{{-8, 8}, {-8, 8}, 41, 41};
  auto field = [&](const std::string& name, const std::vector<std::string>& overrides) {
    return mechanics::compute_field(load_model(name, overrides), grid,
                                    mechanics::ConnectionOptions{});
  };
  const auto limbless = field("serpenoid-granular", {"body.spatial_frequency=0.65"});
  const double a = 2.0 * std::numbers::pi * 0.65;
  const auto [fore, fore_area] =
      band_share(field("lizard-fore-only", {}), limbless, Eigen::Vector2d(1.0, 0.0));
  const auto [hind, hind_area] = band_share(field("lizard-hind-only", {}), limbless,
                                            Eigen::Vector2d(std::cos(a), -std::sin(a)));
  EXPECT_GT(fore, 1.5 * fore_area) << fore << " vs area " << fore_area;
  EXPECT_LT(hind, 1.2 * hind_area) << hind << " vs area " << hind_area;
}

// C4: the robot's sinusoid gait alpha1 = A sin(phi), alpha2 = A sin(phi + psi) at A = 0.8 rad.
// 100 steps agree with 1600 to 1e-5 (docs/claims.md, C4 convergence).
double robot(const std::string& name, double psi, const std::vector<std::string>& overrides = {}) {
  return displacement(name, overrides, "sinusoid:A=0.8,psi=" + std::to_string(psi), 100).exact.x();
}

const std::vector<std::string> kSmallRegulariser = {"solver.regulariser=1e-6"};

TEST(Claims, C4WithBellyTheStandingWaveBeatsTheTravellingWave) {
  const double standing = robot("robot-belly", 10);
  const double travelling = robot("robot-belly", 90);
  EXPECT_NEAR(standing, 0.2074, 1e-3);
  EXPECT_NEAR(travelling, 0.0774, 1e-3);
  EXPECT_GT(standing, 2.0 * travelling);
  // psi = 0 runs back and forth along the contact switch line: no net motion.
  EXPECT_NEAR(robot("robot-belly", 0), 0.0, 1e-9);
}

TEST(Claims, C4WithoutBellyTheStandingWaveBeatsTheTravellingWaveOnceTheRegulariserIsSmall) {
  // At the preset's regulariser (1e-3) the travelling wave is ahead; at 1e-6 (converged to
  // 1 % for psi <= 60, docs/claims.md) the near-standing wave is.
  EXPECT_NEAR(robot("robot-nobelly", 10), 0.3049, 1e-3);
  EXPECT_NEAR(robot("robot-nobelly", 90), 0.3529, 1e-3);
  const double standing = robot("robot-nobelly", 10, kSmallRegulariser);
  const double sixty = robot("robot-nobelly", 60, kSmallRegulariser);
  EXPECT_NEAR(standing, 0.2989, 2e-3);
  EXPECT_NEAR(sixty, 0.2190, 3e-3);
  EXPECT_GT(standing, sixty);
}

// The tangential connection A_x . t, t = (1, 1)/sqrt(2), at distance d either side of the
// diagonal alpha1 = alpha2 through (a, a), and H_x at a shape.
double tangential_jump(const mechanics::Model& model, double a, double d) {
  mechanics::MechanicsWorkspace workspace;
  auto tangential = [&](double r1, double r2) {
    const Eigen::Matrix3Xd A =
        mechanics::local_connection(model, Eigen::Vector2d(r1, r2), workspace);
    return (A(0, 0) + A(0, 1)) / std::sqrt(2.0);
  };
  const double s = d / std::sqrt(2.0);
  return tangential(a + s, a - s) - tangential(a - s, a + s);
}

double height_x(const mechanics::Model& model, const Eigen::Vector2d& r) {
  mechanics::MechanicsWorkspace workspace;
  const Eigen::Matrix3Xd A = mechanics::local_connection(model, r, workspace);
  return mechanics::height_function(model, r, A, mechanics::ConnectionOptions{}, workspace)
      .total.x();
}

TEST(Claims, C4WithoutBellyTheHeightFunctionIsARidgeOnTheDiagonal) {
  const auto nobelly = load_model("robot-nobelly", {});
  const auto belly = load_model("robot-belly", {});
  // The connection jumps across the contact switch within ~1e-4 rad: a ridge of H_x whose
  // integral across it is the jump (about -0.145 BL/rad at (0.4, 0.4)); with belly plates the
  // connection is continuous there.
  EXPECT_NEAR(tangential_jump(nobelly, 0.4, 0.002), -0.145, 0.005);
  EXPECT_NEAR(tangential_jump(nobelly, 0.4, 0.02), -0.145, 0.01);
  EXPECT_LT(std::abs(tangential_jump(belly, 0.4, 0.0002)), 5e-4);  // ~ H_x d
  // Away from the switch lines the no-belly connection is curl-free; the belly one is not.
  EXPECT_LT(std::abs(height_x(nobelly, Eigen::Vector2d(-0.7, 0.5))), 1e-6);
  EXPECT_GT(std::abs(height_x(belly, Eigen::Vector2d(-0.7, 0.5))), 0.03);
}

// The Helmholtz-Hodge curl share of each connection row over the preset's window (+-pi/2), on a
// 41 x 41 grid; docs/claims.md's table has 81, 161 and 321 points (x row: belly 0.686, 0.688,
// 0.689; no belly 0.920, 0.923, 0.924).
std::array<double, 3> curl_shares(const std::string& name,
                                  const std::vector<std::string>& overrides = {}) {
  const auto model = load_model(name, overrides);
  const mechanics::FieldGrid grid{model.field.r1, model.field.r2, 41, 41};
  mechanics::ConnectionOptions options;
  options.linearity_directions = 0;
  const auto shares = mechanics::connection_shares(mechanics::compute_field(model, grid, options));
  return {shares[0].divergence_free, shares[1].divergence_free, shares[2].divergence_free};
}

TEST(Claims, C4WithoutBellyTheConnectionIsNotNearlyCurlFree) {
  // The x row's curl share is larger without belly plates (the connection's jump across the
  // contact switch is a vortex sheet), 0.67 at the regulariser 1e-6; the y row has little curl
  // with or without.
  const auto belly = curl_shares("robot-belly");
  const auto nobelly = curl_shares("robot-nobelly");
  EXPECT_NEAR(belly[0], 0.6862, 2e-3);
  EXPECT_NEAR(nobelly[0], 0.9138, 2e-3);
  EXPECT_NEAR(belly[1], 0.1048, 2e-3);
  EXPECT_NEAR(nobelly[1], 0.0930, 2e-3);
  EXPECT_NEAR(belly[2], 0.3132, 2e-3);
  EXPECT_NEAR(nobelly[2], 0.4414, 2e-3);
  EXPECT_NEAR(curl_shares("robot-nobelly", kSmallRegulariser)[0], 0.6424, 2e-3);
}

TEST(Claims, C5TheStandingWaveWinsOnTheBellyRobotUnderEveryLaw) {
  // docs/claims.md, C5: the same gaits with the substrate's law replaced.
  const std::vector<std::string> coulomb = {
      "substrate={law=\"coulomb\", mu_t=2.0, mu_f=1.0, mu_b=1.5}"};
  const std::vector<std::string> viscous = {"substrate={law=\"viscous\", drag_ratio=2.0}"};
  EXPECT_NEAR(robot("robot-belly", 10, coulomb), 0.2387, 1e-3);
  EXPECT_NEAR(robot("robot-belly", 90, coulomb), 0.1283, 1e-3);
  EXPECT_NEAR(robot("robot-belly", 10, viscous), 0.1405, 1e-3);
  EXPECT_NEAR(robot("robot-belly", 90, viscous), 0.1062, 1e-3);
  // Without belly plates the feet alone carry the robot: the isotropic foot law is the same
  // friction under Coulomb as under the granular law (C_S = 0), so the displacement is too.
  std::vector<std::string> small = coulomb;
  small.push_back("solver.regulariser=1e-6");
  small.push_back("solver.tolerance=1e-10");
  EXPECT_NEAR(robot("robot-nobelly", 10, small), 0.2989, 2e-3);
  EXPECT_NEAR(robot("robot-nobelly", 10, viscous), 0.2154, 1e-3);
  EXPECT_GT(robot("robot-nobelly", 10, viscous), robot("robot-nobelly", 90, viscous));
}

}  // namespace
}  // namespace undulate::mechanics_io
