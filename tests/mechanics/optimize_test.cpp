#include "undulate/mechanics/optimize.hpp"

#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_models.hpp"
#include "undulate/core/error.hpp"
#include "undulate/mechanics_io/optimize_report.hpp"

namespace undulate::mechanics {
namespace {

using testing::preset;

// The exact forward displacement per cycle (1000 Magnus steps), as the sweep and `undulate gait`
// compute it.
double exact_x(const Model& model, const FourierGait& gait) {
  MechanicsWorkspace workspace;
  return exact_displacement(model, gait, LieIntegrationOptions{LieScheme::magnus4, 1000}, workspace)
      .x();
}

// The best exact_x of a σ × angle grid (σ = 0, 0.25, …, 1; angle −90, −60, …, 90°) of clockwise
// centred ellipses of semi-major axis a.
double best_of_sweep(const Model& model, double a) {
  double best = -1e300;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 6; ++j) {
      const FourierGait gait =
          ellipse_gait(Eigen::Vector2d::Zero(), a, 0.25 * i, -90.0 + 30.0 * j, true);
      best = std::max(best, exact_x(model, gait));
    }
  }
  return best;
}

class GranularSerpenoid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // 16 elements keep the sanitizer build's run short; the tests compare the optimiser with
    // sweeps and solves of this same model.
    model_ = std::make_unique<Model>(preset(
        "serpenoid-granular", {"body.elements=16", "body.contact_quadrature=\"split-segments\""}));
    ConnectionOptions connection;
    connection.linearity_directions = 0;
    const Field field =
        compute_field(*model_, FieldGrid{{-8.0, 8.0}, {-8.0, 8.0}, 101, 101}, connection);
    interpolant_ = std::make_unique<HeightInterpolant>(field);
  }
  static void TearDownTestSuite() {
    interpolant_.reset();
    model_.reset();
  }
  static std::unique_ptr<Model> model_;
  static std::unique_ptr<HeightInterpolant> interpolant_;
};
std::unique_ptr<Model> GranularSerpenoid::model_;
std::unique_ptr<HeightInterpolant> GranularSerpenoid::interpolant_;

// The interpolated ∬H (101 × 101 field over [−8, 8]², bicubic) against stokes_estimate, which
// solves for H at every quadrature node, on loops of several sizes, shapes and directions.
TEST_F(GranularSerpenoid, InterpolatedStokesAgreesWithStokesEstimate) {
  struct Loop {
    Eigen::Vector2d centre;
    double a, sigma, angle;
    bool clockwise;
  };
  const std::vector<Loop> loops = {{{0.0, 0.0}, 6.0, 0.5, 45.0, true},
                                   {{0.0, 0.0}, 4.0, 1.0, 0.0, true},
                                   {{0.0, 0.0}, 7.5, 0.3, -30.0, false},
                                   {{1.0, -2.0}, 3.0, 0.7, 80.0, true},
                                   {{0.0, 0.0}, 1.5, 1.0, 0.0, true}};
  MechanicsWorkspace workspace;
  // The interpolant's field uses the fields' quadrature: solve with the same one.
  const Model split = resolve_quadrature(*model_, Model::TrunkQuadrature::split_segments);
  for (const Loop& loop : loops) {
    const FourierGait gait =
        ellipse_gait(loop.centre, loop.a, loop.sigma, loop.angle, loop.clockwise);
    const Eigen::Vector3d solved = stokes_estimate(split, gait, GaitOptions{}, workspace);
    const Eigen::Vector3d interpolated = interpolant_->stokes(gait);
    const double scale = std::max(solved.cwiseAbs().maxCoeff(), 0.05);
    const double error = (interpolated - solved).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(error, 1e-3) << "a = " << loop.a << ", sigma = " << loop.sigma << ": solved "
                           << solved.transpose() << ", interpolated " << interpolated.transpose();
    RecordProperty("relative_error_a" + std::to_string(loop.a), std::to_string(error));
  }
}

// Keys' cubic convolution reproduces polynomials of degree ≤ 2 in each coordinate exactly (away
// from the edge cells, where the stencil is clamped).
TEST(HeightInterpolant, ReproducesQuadraticPolynomials) {
  Field field;
  field.grid = FieldGrid{{-2.0, 2.0}, {-1.0, 3.0}, 21, 17};
  auto h = [](const Eigen::Vector2d& r) {
    return Eigen::Vector3d(1.0 + r.x() - 2.0 * r.y(), r.x() * r.x() * r.y(),
                           r.x() * r.x() * r.y() * r.y() - r.y() * r.y());
  };
  for (int k = 0; k < field.grid.size(); ++k) {
    FieldPoint point;
    point.shape = field.grid.shape(k);
    point.height.total = h(point.shape);
    field.points.push_back(point);
  }
  const HeightInterpolant interpolant(field);
  for (const Eigen::Vector2d& r :
       {Eigen::Vector2d(0.13, 0.77), Eigen::Vector2d(-1.41, 2.3), Eigen::Vector2d(1.5, -0.5)}) {
    EXPECT_LT((interpolant(r) - h(r)).cwiseAbs().maxCoeff(), 1e-12) << r.transpose();
  }
}

// `undulate optimize serpenoid-granular --family ellipse --fix a=6` (the default exact objective:
// the Stokes search, then the exact polish): the exact displacement of its optimum is at least the
// best of a σ × angle sweep at a = 6. The Stokes stage alone maximises ∬H_x: its optimum is at
// least the sweep's best interpolated ∬H_x.
TEST_F(GranularSerpenoid, OptimumBeatsTheSigmaAngleSweepAtFixedAmplitude) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.fixed[0] = 6.0;
  const OptimizeSummary summary = optimize_gait(*model_, options);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_EQ(summary.algorithm, "LN_BOBYQA");
  EXPECT_EQ(summary.parameters, (std::vector<std::string>{"sigma", "angle"}));
  EXPECT_EQ(summary.runs.back().stage, "polish");
  const double sweep = best_of_sweep(*model_, 6.0);
  // To the polish's tolerance (ftol_rel 1e-6): at a = 6 the optimum is the circle, whose exact_x
  // depends on the angle only through the phase the cycle starts at.
  EXPECT_GE(summary.displacement.exact.x(), sweep - 1e-6)
      << std::setprecision(10) << summary.displacement.exact.x() << " vs " << sweep << ", optimum "
      << summary.parameters_at_optimum.transpose();
  RecordProperty("exact_optimum_exact_x", std::to_string(summary.displacement.exact.x()));
  RecordProperty("sweep_best_exact_x", std::to_string(sweep));
  for (const auto& run : summary.runs) EXPECT_TRUE(run.converged) << run.result;

  options.objective = OptimizeObjective::stokes;
  const OptimizeSummary stokes = optimize_gait(*model_, options);
  ASSERT_TRUE(stokes.success) << stokes.message;
  double sweep_stokes = -1e300;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 6; ++j) {
      sweep_stokes = std::max(
          sweep_stokes,
          interpolant_
              ->stokes(ellipse_gait(Eigen::Vector2d::Zero(), 6.0, 0.25 * i, -90.0 + 30.0 * j, true))
              .x());
    }
  }
  EXPECT_GE(stokes.objective, sweep_stokes - 1e-12);
  EXPECT_DOUBLE_EQ(stokes.objective, stokes.interpolated_stokes.x());
  ASSERT_TRUE(stokes.displacement.stokes.has_value());
  EXPECT_NEAR(stokes.displacement.stokes->x(), stokes.objective, 2e-3);
  RecordProperty("stokes_optimum_exact_x", std::to_string(stokes.displacement.exact.x()));
}

// Free amplitude: the optimum beats the sweep at its own amplitude.
TEST_F(GranularSerpenoid, FreeAmplitudeOptimumBeatsTheSweepAtItsAmplitude) {
  const OptimizeSummary summary = optimize_gait(*model_, default_optimize_options(*model_));
  ASSERT_TRUE(summary.success) << summary.message;
  const double a = summary.parameters_at_optimum[0];
  const double sweep = best_of_sweep(*model_, a);
  EXPECT_GE(summary.displacement.exact.x(), sweep) << "a = " << a;
  RecordProperty("optimum", "a " + std::to_string(a) + " exact_x " +
                                std::to_string(summary.displacement.exact.x()) + " sweep " +
                                std::to_string(sweep));
}

// The exact objective polishes the Stokes optimum: never worse in exact_x than the Stokes optimum.
TEST_F(GranularSerpenoid, ExactPolishImprovesTheExactDisplacement) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.starts = 3;
  options.objective = OptimizeObjective::stokes;
  const OptimizeSummary stokes = optimize_gait(*model_, options);
  options.objective = OptimizeObjective::exact;
  const OptimizeSummary exact = optimize_gait(*model_, options);
  ASSERT_TRUE(exact.success) << exact.message;
  EXPECT_EQ(exact.runs.back().stage, "polish");
  EXPECT_GE(exact.displacement.exact.x(), stokes.displacement.exact.x() - 1e-7);
  EXPECT_NEAR(exact.objective, exact.displacement.exact.x(), 1e-4);  // 400 vs 1000 steps
}

// Per unit path length: the objective is ∬H_x / ∮|r'|.
TEST_F(GranularSerpenoid, PerPathLengthObjective) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.per_path_length = true;
  options.objective = OptimizeObjective::stokes;
  options.starts = 3;
  const OptimizeSummary summary = optimize_gait(*model_, options);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_NEAR(summary.objective, summary.interpolated_stokes.x() / summary.path_length, 1e-12);
  const FourierGait circle = ellipse_gait(Eigen::Vector2d::Zero(), 3.0, 1.0, 0.0, true);
  EXPECT_NEAR(path_length(circle), 2.0 * std::numbers::pi * 3.0, 1e-9);
}

// The Fourier family with one harmonic contains every ellipse: it does at least as well.
TEST_F(GranularSerpenoid, FourierOneHarmonicMatchesTheEllipseFamily) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.objective = OptimizeObjective::stokes;
  options.starts = 4;
  const OptimizeSummary ellipse = optimize_gait(*model_, options);
  mechanics_io::parse_family("fourier:1", options);
  const OptimizeSummary fourier = optimize_gait(*model_, options);
  ASSERT_TRUE(fourier.success) << fourier.message;
  EXPECT_EQ(fourier.algorithm, "LN_COBYLA");
  EXPECT_GE(fourier.objective, ellipse.objective - 1e-3 * std::abs(ellipse.objective));
}

// An optimiser that stops at its evaluation limit says so; never a silent value.
TEST_F(GranularSerpenoid, EvaluationLimitIsAFailure) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.max_evaluations = 3;
  options.objective = OptimizeObjective::stokes;
  options.starts = 2;
  const OptimizeSummary summary = optimize_gait(*model_, options);
  EXPECT_FALSE(summary.success);
  EXPECT_FALSE(summary.gait.has_value());
  EXPECT_NE(summary.message.find("evaluation limit"), std::string::npos) << summary.message;
  for (const auto& run : summary.runs) {
    EXPECT_EQ(run.nlopt_result, 5);
    EXPECT_FALSE(run.converged);
  }
}

// An exact polish stopped at its evaluation limit fails the optimisation; the Stokes optimum it
// started from is still reported (with the reason), not passed off as converged.
TEST_F(GranularSerpenoid, PolishThatDoesNotConvergeIsAFailure) {
  OptimizeOptions options = default_optimize_options(*model_);
  options.fixed[0] = 6.0;
  options.starts = 1;
  options.polish_evaluations = 1;
  const OptimizeSummary summary = optimize_gait(*model_, options);
  EXPECT_FALSE(summary.success);
  EXPECT_NE(summary.message.find("the exact polish of start 0 did not converge"), std::string::npos)
      << summary.message;
  EXPECT_EQ(summary.runs.back().stage, "polish");
  EXPECT_FALSE(summary.runs.back().converged);
  EXPECT_TRUE(summary.gait.has_value());
}

// γ = 0.45: the unconstrained optimum tips over for a third of its cycle; with the constraint every
// sampled phase of the optimum is upright, at a cost in displacement.
TEST(Optimize, NoTipoverConstraintHolds) {
  const Model model = preset("lizard-kadwa", {"limbs.gamma=0.45", "body.elements=32"});
  OptimizeOptions options = default_optimize_options(model);
  options.objective = OptimizeObjective::stokes;
  options.field_points = 31;
  options.starts = 4;
  options.tipover_samples = 200;
  options.report.integration.steps = 200;
  const OptimizeSummary free = optimize_gait(model, options);
  ASSERT_TRUE(free.success) << free.message;
  EXPECT_GT(free.displacement.tipover_fraction, 0.1);
  options.no_tipover = true;
  const OptimizeSummary upright = optimize_gait(model, options);
  ASSERT_TRUE(upright.success) << upright.message;
  EXPECT_EQ(upright.algorithm, "LN_COBYLA");
  MechanicsWorkspace workspace;
  EXPECT_EQ(tipover_fraction(model, *upright.gait, 200, workspace), 0.0);
  EXPECT_LT(upright.objective, free.objective);
}

// In a window of ±12 1/BL the lizard's body crosses itself beyond |w| ≈ 8.9 for shapes between
// about −63° and 15° (and 117° to 180°) from the w₁ axis. Its optima stay clear of that region
// by themselves (the free ellipse's optimum is a circle of a = 6.2); an ellipse fixed at
// a = 11 along −20° has both ends in it, so the constraint must make the search fail loudly.
TEST(Optimize, NoCollisionConstraintHolds) {
  const Model model =
      preset("lizard-kadwa", {"body.elements=32", "field.r1=[-12, 12]", "field.r2=[-12, 12]"});
  MechanicsWorkspace workspace;
  EXPECT_GT(
      collision_fraction(model, testing::parse_gait("circle:r=11,direction=cw"), 200, workspace),
      0.1);
  EXPECT_EQ(
      collision_fraction(model, testing::parse_gait("circle:r=6,direction=cw"), 200, workspace),
      0.0);
  OptimizeOptions options = default_optimize_options(model);
  options.objective = OptimizeObjective::stokes;
  options.field_points = 31;
  options.starts = 2;
  options.fixed[0] = 11.0;
  options.fixed[2] = -20.0;
  options.tipover_samples = 200;
  options.report.integration.steps = 200;
  const OptimizeSummary free = optimize_gait(model, options);
  ASSERT_TRUE(free.success) << free.message;
  EXPECT_GT(collision_fraction(model, *free.gait, 200, workspace), 0.0);
  options.no_collision = true;
  const OptimizeSummary clear = optimize_gait(model, options);
  EXPECT_EQ(clear.algorithm, "LN_COBYLA");
  EXPECT_FALSE(clear.success);
  EXPECT_NE(clear.runs.front().failure.find("crosses itself"), std::string::npos)
      << clear.runs.front().failure;
  // Free the amplitude and the constrained optimum is clear of the region.
  options.fixed[0] = std::nullopt;
  const OptimizeSummary smaller = optimize_gait(model, options);
  ASSERT_TRUE(smaller.success) << smaller.message;
  EXPECT_EQ(collision_fraction(model, *smaller.gait, 200, workspace), 0.0);
}

TEST(Optimize, ArgumentsAreCheckedAndNamed) {
  const Model model = preset("purcell-viscous");
  OptimizeOptions options = default_optimize_options(model);
  auto message = [&](auto call) {
    try {
      call();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // The library names the option and the text, never a CLI flag (the CLI adds "--").
  std::vector<std::string> messages;
  auto expect = [&](auto call, const std::string& expected) {
    messages.push_back(message(call));
    EXPECT_EQ(messages.back(), expected);
  };
  expect([&] { mechanics_io::parse_family("spline", options); },
         "family spline: expected ellipse or fourier:K with K from 1 to 10");
  expect([&] { mechanics_io::parse_family("fourier:0", options); },
         "family fourier:0: expected ellipse or fourier:K with K from 1 to 10");
  expect([&] { mechanics_io::apply_fix("psi=3", options); },
         "fix psi=3: unknown key 'psi' (expected one of a, sigma, angle, cx, cy, direction)");
  expect([&] { mechanics_io::apply_fix("a6", options); },
         "fix a6: expected KEY=VALUE (KEY: a, sigma, angle, cx, cy, direction)");
  expect([&] { mechanics_io::apply_fix("sigma=2", options); },
         "fix sigma=2: sigma must be in [0, 1]");
  expect([&] { mechanics_io::apply_fix("direction=up", options); },
         "fix direction=up: direction must be cw or ccw, got 'up'");
  expect([&] { mechanics_io::apply_free("psi", options); },
         "free psi: unknown key 'psi' (expected one of a, sigma, angle, cx, cy, direction)");
  expect([&] { mechanics_io::parse_amplitude("2:1", options); },
         "amplitude 2:1: expected MIN:MAX with 0 < MIN <= MAX");
  options.objective = OptimizeObjective::stokes;
  mechanics_io::apply_free("direction", options);
  EXPECT_FALSE(options.clockwise.has_value());
  mechanics_io::apply_fix("sigma=0.5", options);
  mechanics_io::apply_free("cx", options);
  EXPECT_EQ(options.fixed[1], 0.5);
  EXPECT_FALSE(options.fixed[3].has_value());
  EXPECT_THROW(optimize_gait(preset("lizard-kadwa", {"limbs.contact=\"schedule\""}), options),
               InputError);
  messages.push_back(message(
      [&] { optimize_gait(preset("lizard-kadwa", {"limbs.contact=\"schedule\""}), options); }));
  EXPECT_NE(messages.back().find("no height function for the Stokes objective; use the exact "
                                 "objective"),
            std::string::npos)
      << messages.back();
  for (const auto& m : messages) EXPECT_EQ(m.find("--"), std::string::npos) << m;
}

// Options no loop in the window can satisfy are refused before any field is computed, naming
// the parameter; numbers print compactly (a fixed cx = 1e308 had run, then printed a 300-digit
// window excess; `lizard-kadwa --amplitude 100:200` had run, then failed; probe findings).
TEST(Optimize, OptionsNoLoopInTheWindowSatisfiesAreRefused) {
  const Model model = preset("serpenoid-viscous");  // window [-8, 8]²
  const OptimizeOptions defaults = default_optimize_options(model);
  auto refusal = [&](const std::function<void(OptimizeOptions&)>& change) {
    OptimizeOptions options = defaults;
    change(options);
    try {
      check_optimize_options(options);
    } catch (const OptimizeOptionError& e) {
      EXPECT_EQ(std::string(e.what()), "optimize: " + e.detail());
      return e.parameter() + ": " + e.detail();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal([](OptimizeOptions&) {}), "accepted");
  EXPECT_EQ(refusal([](OptimizeOptions& o) { o.fixed[3] = 1e308; }),
            "fixed.cx: cx = 1e+308 is outside the search window's r1 range [-8, 8]");
  EXPECT_EQ(refusal([](OptimizeOptions& o) { o.fixed[4] = -8.5; }),
            "fixed.cy: cy = -8.5 is outside the search window's r2 range [-8, 8]");
  // Free angle and σ: the largest ellipse is the segment along the diagonal, 8√2 (+ 0.2 %).
  EXPECT_EQ(refusal([](OptimizeOptions& o) {
              o.amplitude = {100.0, 200.0};
            }),
            "amplitude: the smallest amplitude a = 100 exceeds 11.359, the largest semi-major "
            "axis of an ellipse inside the search window r1 [-8, 8], r2 [-8, 8] (centre cx = 0, "
            "cy = 0)");
  EXPECT_EQ(refusal([](OptimizeOptions& o) { o.amplitude = {11.3, 12.0}; }), "accepted");
  EXPECT_EQ(refusal([](OptimizeOptions& o) { o.fixed[0] = 12.0; }).substr(0, 25),
            "fixed.a: a = 12 exceeds 1");
  // A circle needs room on every side of its centre; a fixed angle along r₁ only along r₁.
  EXPECT_THAT(refusal([](OptimizeOptions& o) {
                o.fixed[1] = 1.0;
                o.amplitude = {8.1, 9.0};
              }),
              ::testing::HasSubstr("amplitude: the smallest amplitude a = 8.1 exceeds 8.032, the"));
  EXPECT_EQ(refusal([](OptimizeOptions& o) {
              o.fixed[1] = 0.0;
              o.fixed[2] = 0.0;
              o.amplitude = {8.0, 9.0};
            }),
            "accepted");
  EXPECT_THAT(refusal([](OptimizeOptions& o) {
                o.fixed[0] = 2.0;
                o.fixed[1] = 1.0;
                o.fixed[3] = 7.0;
              }),
              ::testing::HasSubstr("fixed.a: a = 2 exceeds 1.032, the largest semi-major axis of "
                                   "an ellipse inside the search window r1 [-8, 8], r2 [-8, 8] "
                                   "(centre cx = 7, cy = 0, sigma = 1)"));
  EXPECT_EQ(refusal([](OptimizeOptions& o) {
              o.fixed[3].reset();
              o.fixed[1] = 1.0;
              o.amplitude = {8.0, 9.0};
            }),
            "accepted");
  // Fourier loops start as ellipses of a >= the smallest amplitude.
  EXPECT_THAT(refusal([](OptimizeOptions& o) {
                o.family = GaitFamily::fourier;
                o.amplitude = {12.0, 20.0};
              }),
              ::testing::HasSubstr("amplitude: the smallest amplitude a = 12 exceeds 11.359,"));
  EXPECT_THAT(
      refusal([](OptimizeOptions& o) {
        o.window_r1 = {-std::numeric_limits<double>::infinity(), 1.0};
      }),
      ::testing::HasSubstr("window: the search window r1 [-inf, 1], r2 [-8, 8] is not finite"));
  // optimize_gait refuses them too, before its field.
  OptimizeOptions options = defaults;
  options.fixed[3] = 1e308;
  EXPECT_THROW(optimize_gait(model, options), OptimizeOptionError);
}

TEST(Optimize, SpecOfTheOptimumReadsBack) {
  const Model model = preset("purcell-viscous");
  OptimizeOptions options = default_optimize_options(model);
  options.starts = 2;
  options.field_points = 41;
  options.objective = OptimizeObjective::stokes;
  options.clockwise.reset();
  const OptimizeSummary summary = optimize_gait(model, options);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_EQ(summary.runs.size(), 4u);  // both directions per start
  const FourierGait back = testing::parse_gait(mechanics_io::optimum_spec(options, summary));
  for (double phi : {0.0, 1.0, 2.5}) {
    EXPECT_LT((back.shape(phi) - summary.gait->shape(phi)).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace undulate::mechanics
