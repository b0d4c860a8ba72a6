// The numbers docs/claims.md reports for the paper's claims C2 and C3, recomputed on the same
// models (scripts/claims_limbs.sh computes the full tables).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

using mechanics::GaitDisplacement;

GaitDisplacement run(const std::vector<std::string>& overrides, const std::string& gait) {
  const auto model = load_model("lizard-kadwa", overrides);
  mechanics::GaitOptions options;
  options.integration.steps = 200;
  options.estimate_error = false;
  options.stokes_radial = 2;
  options.stokes_angular = 8;
  mechanics::MechanicsWorkspace workspace;
  return mechanics::gait_displacement(model, parse_gait(gait), options, workspace);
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

}  // namespace
}  // namespace undulate::mechanics_io
