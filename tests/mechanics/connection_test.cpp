#include "undulate/mechanics/connection.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test_models.hpp"
#include "undulate/mechanics/field.hpp"

namespace undulate::mechanics {
namespace {

using testing::preset;

TEST(Connection, PurcellSwimmerAtTheStraightShape) {
  // science.md §8: A(0) = [[0, 0], [1/18, 1/18], [7/27, −7/27]].
  const Model model = preset("purcell-viscous");
  MechanicsWorkspace ws;
  const Eigen::Matrix3Xd a = local_connection(model, Eigen::Vector2d::Zero(), ws);
  Eigen::Matrix<double, 3, 2> expected;
  expected << 0.0, 0.0, 1.0 / 18.0, 1.0 / 18.0, 7.0 / 27.0, -7.0 / 27.0;
  EXPECT_LT((a - expected).cwiseAbs().maxCoeff(), 1e-12) << a;
}

TEST(Connection, PurcellHeightFunctionAtTheOriginIsFiveKMinusOneOver243) {
  for (double k : {2.0, 3.0, 0.5}) {
    const Model model = preset("purcell-viscous", {"substrate.drag_ratio=" + std::to_string(k)});
    MechanicsWorkspace ws;
    const Eigen::Vector2d r = Eigen::Vector2d::Zero();
    const auto a = local_connection(model, r, ws);
    const auto h = height_function(model, r, a, {}, ws);
    EXPECT_NEAR(h.total.x(), 5.0 * (k - 1.0) / 243.0, 1e-6) << "k=" << k;
    // Better than the published GSP grid value 0.02031 by a wide margin.
    if (k == 2.0) {
      EXPECT_LT(std::abs(h.total.x() - 0.0205761), 1e-7);
    }
  }
}

TEST(Connection, IsotropicDragHasNoTranslationalHeightFunctionInTheCentroidFrame) {
  // With k = 1 the drag-weighted centroid never moves, so in the com-mean frame A_x = A_y = 0 and
  // H_x = H_y = 0 at every shape; only rotation remains (the "falling cat").
  const Model model = preset("purcell-viscous", {"substrate.drag_ratio=1", "body.frame=com-mean"});
  MechanicsWorkspace ws;
  for (const Eigen::Vector2d& r :
       {Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d(1.2, 0.9), Eigen::Vector2d(-1.5, 0.2)}) {
    const auto a = local_connection(model, r, ws);
    const auto h = height_function(model, r, a, {}, ws);
    EXPECT_LT(a.topRows<2>().cwiseAbs().maxCoeff(), 1e-14) << r.transpose();
    EXPECT_LT(h.total.head<2>().cwiseAbs().maxCoeff(), 1e-7) << r.transpose();
    EXPECT_GT(std::abs(h.total.z()), 1e-3) << r.transpose();
  }
}

TEST(Connection, StraightSymmetricBodyHasNoForwardConnectionUnderEveryLaw) {
  for (const char* name :
       {"serpenoid-viscous", "serpenoid-coulomb", "serpenoid-granular", "purcell-viscous"}) {
    const Model model = preset(name);
    MechanicsWorkspace ws;
    const auto a = local_connection(model, Eigen::Vector2d::Zero(), ws);
    EXPECT_LT(a.row(0).cwiseAbs().maxCoeff(), 1e-10) << name << "\n" << a;
  }
}

TEST(Connection, ColumnsAreExactForLinearLawsAndTheLinearityErrorIsReportedOtherwise) {
  MechanicsWorkspace ws;
  const Eigen::Vector2d r(3.0, -2.0);
  const Model viscous = preset("serpenoid-viscous");
  const auto av = local_connection(viscous, r, ws);
  EXPECT_EQ(linearity_error(viscous, r, av, {}, ws), 0.0);
  const Eigen::Vector2d u(0.6, 0.8);
  EXPECT_NEAR((body_velocity(viscous, r, u, ws).vector() - av * u).norm(), 0.0, 1e-13);

  const Model granular = preset("serpenoid-granular");
  const auto ag = local_connection(granular, r, ws);
  const double error = linearity_error(granular, r, ag, {}, ws);
  EXPECT_GT(error, 1e-4);
  EXPECT_LT(error, 1.0);
}

// The height function reuses ∂F/∂ξ from the connection's own solves when its arguments are that
// solve's shape and connection, and evaluates it otherwise: the two agree. So do the linearity
// diagnostic's solves from A(r)u and from a nearby shape's solutions.
TEST(Connection, ReusedSolverJacobiansAndWarmStartsChangeNothing) {
  // On split segments: the cached linearisations of the column solves, as a field uses them.
  const Model model =
      resolve_quadrature(preset("serpenoid-granular"), Model::TrunkQuadrature::split_segments);
  const Eigen::Vector2d r(2.0, 3.0), nearby(2.1, 3.05);
  MechanicsWorkspace ws;
  const Eigen::Matrix3Xd a = local_connection(model, r, ws);
  ASSERT_EQ(ws.column_solutions.stiffness.size(), 2u);
  const HeightFunction reused = height_function(model, r, a, {}, ws);
  MechanicsWorkspace fresh;
  const HeightFunction evaluated = height_function(model, r, a, {}, fresh);
  EXPECT_LT((reused.total - evaluated.total).norm(), 1e-9 * evaluated.total.norm());
  // A connection that is not the last solve's is not paired with its Jacobians.
  const Eigen::Matrix3Xd other = local_connection(model, nearby, ws);
  EXPECT_LT((height_function(model, r, a, {}, ws).total - evaluated.total).norm(),
            1e-9 * evaluated.total.norm());
  // And the Jacobians kept are the nearby shape's own.
  MechanicsWorkspace fresh_nearby;
  const HeightFunction nearby_evaluated = height_function(model, nearby, other, {}, fresh_nearby);
  const Eigen::Matrix3Xd other_again = local_connection(model, nearby, ws);
  EXPECT_LT(
      (height_function(model, nearby, other_again, {}, ws).total - nearby_evaluated.total).norm(),
      1e-9 * nearby_evaluated.total.norm());

  // The diagnostic warm-started from one nearby shape, then extrapolated from two, three, four
  // (and still four, the oldest dropped).
  const double cold = linearity_error(model, r, a, {}, ws);
  EXPECT_GT(cold, 1e-3);
  LinearityWarmStart directions;
  for (int back = 5; back >= 1; --back) {
    const Eigen::Vector2d earlier = r + back * (nearby - r);
    linearity_error(model, earlier, local_connection(model, earlier, ws), {}, ws, &directions);
    ASSERT_EQ(directions.deviations.size(), std::min<std::size_t>(6 - back, 4));
    ASSERT_EQ(directions.deviations.front().cols(), 2);
    LinearityWarmStart copy = directions;
    EXPECT_NEAR(linearity_error(model, r, a, {}, ws, &copy), cold, 1e-7) << back;
  }
}

TEST(Connection, AFieldsWarmStartsChangeNothing) {
  // Along a row each point's solves start from A extrapolated from the last points' A and ∂A/∂r₁
  // (where the last was well conditioned; from the fourth point on, the quintic through three) and
  // the diagnostic's from the last deviations (cubic from the fifth): every point equals its own
  // cold solve to the tolerance.
  for (const char* name : {"serpenoid-granular", "lizard-kadwa"}) {
    const Model model = preset(name);
    const Field field = compute_field(model, FieldGrid{{-4.0, 4.0}, {-3.0, 3.0}, 7, 3}, {});
    const Model resolved = resolve_quadrature(model, Model::TrunkQuadrature::split_segments);
    for (const FieldPoint& point : field.points) {
      MechanicsWorkspace cold;
      const Eigen::Matrix3Xd a = local_connection(resolved, point.shape, cold);
      EXPECT_LT((point.connection - a).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff())
          << name << " at " << point.shape.transpose();
      EXPECT_NEAR(point.linearity_error, linearity_error(resolved, point.shape, a, {}, cold), 1e-6)
          << name;
    }
  }
}

// ∂A/∂r_axis by a 4-point stencil of solved connections (solves started from `hint`).
Eigen::Matrix3Xd stencil_derivative(const Model& model, const Eigen::Vector2d& r, int axis,
                                    double step, MechanicsWorkspace& ws,
                                    const Eigen::Matrix3Xd* hint = nullptr) {
  auto at = [&](double offset) {
    Eigen::Vector2d p = r;
    p(axis) += offset;
    return local_connection(model, p, ws, hint);
  };
  return (-at(2 * step) + 8 * at(step) - 8 * at(-step) + at(-2 * step)) / (12 * step);
}

// dA = ∂A₂/∂r₁ − ∂A₁/∂r₂ by the stencil.
Eigen::Vector3d stencil_exterior_derivative(const Model& model, const Eigen::Vector2d& r,
                                            double step, MechanicsWorkspace& ws,
                                            const Eigen::Matrix3Xd* hint = nullptr) {
  return stencil_derivative(model, r, 0, step, ws, hint).col(1) -
         stencil_derivative(model, r, 1, step, ws, hint).col(0);
}

TEST(Connection, HeightFunctionMatchesAnIndependentFiniteDifference) {
  // dA from the connection at r ± h with a different, larger step and a 4-point stencil: solved
  // differences (anisotropic Coulomb) and implicit differentiation (granular, the lizard).
  // The rate-independent presets also on split segments (a field's trunk), where implicit
  // differentiation linearises the segments' laws.
  for (const char* name : {"serpenoid-coulomb", "serpenoid-granular", "lizard-kadwa",
                           "serpenoid-granular split", "lizard-kadwa split"}) {
    const std::string label = name;
    const bool split = label.ends_with(" split");
    const Model loaded = preset(split ? label.substr(0, label.size() - 6) : label);
    const Model model =
        split ? resolve_quadrature(loaded, Model::TrunkQuadrature::split_segments) : loaded;
    MechanicsWorkspace ws;
    const Eigen::Vector2d r(2.0, 3.0);
    const auto a = local_connection(model, r, ws);
    const auto h = height_function(model, r, a, {}, ws);
    const Eigen::Vector3d da = stencil_exterior_derivative(model, r, 1e-2, ws);
    EXPECT_LT((h.exterior_derivative - da).cwiseAbs().maxCoeff(), 1e-5) << name;
    EXPECT_NEAR((h.total - h.exterior_derivative - h.bracket).norm(), 0.0, 1e-15) << name;
  }
}

TEST(Connection, ImplicitDifferentiationNeverDifferencesTheSegmentsLaw) {
  // ∂F/∂r of the force balance with each segment's law linearised at the solution, exact (the
  // robot's own frame) or by central differences (a frame with an offset): the law's curvature
  // (1/ε near a stopping point) enters neither. At this shape of the robot with belly plates,
  // differencing the full residual at h = 1e-4 was off by 1.3e-7 in dA_y (2.6e-6 of it); a
  // 4-point stencil of solved columns at 1e-3 (truncation ~1e-10; measured 1.5e-10 from the
  // linearised difference, 1.8e-10 from the exact one) is the reference.
  const Eigen::Vector2d r(-1.09956, 1.09956);  // inside a cell of the offset's 9-point grid
  for (const std::vector<std::string>& frame :
       {std::vector<std::string>{},
        std::vector<std::string>{"body.frame=\"minimum-perturbation\"", "body.frame_points=9"}}) {
    const Model model = preset("robot-belly", frame);
    ASSERT_EQ(model.body.has_position_hessians(), frame.empty());
    MechanicsWorkspace ws;
    const Eigen::Matrix3Xd a = local_connection(model, r, ws);
    const HeightFunction h = height_function(model, r, a, {}, ws);
    const Eigen::Vector3d da = stencil_exterior_derivative(model, r, 1e-3, ws, &a);
    ASSERT_GT(da.norm(), 0.02);
    EXPECT_LT((h.exterior_derivative - da).cwiseAbs().maxCoeff(), 1e-8) << frame.size();
  }
}

TEST(Connection, ImplicitDifferentiationGivesBothColumnsAlongR1) {
  // ∂A/∂r₁ in full (a row's starts extrapolate with it) against a 4-point stencil of solved
  // connections; only where the differentiation is implicit: with ∂F/∂r exact (a body of segments,
  // with and without legs) and differenced (a frame with an offset).
  const std::vector<std::pair<const char*, std::vector<std::string>>> models = {
      {"serpenoid-granular", {}},
      {"lizard-kadwa", {}},
      {"serpenoid-granular", {"body.frame=\"minimum-perturbation\"", "body.frame_points=9"}}};
  for (const auto& [name, overrides] : models) {
    const Model model =
        resolve_quadrature(preset(name, overrides), Model::TrunkQuadrature::split_segments);
    ASSERT_EQ(model.body.has_position_hessians(), overrides.empty()) << name;
    MechanicsWorkspace ws;
    // Inside a cell of the frame's interpolated offset (its knots 2 apart), where it is smooth.
    const Eigen::Vector2d r(2.7, 3.3);
    const Eigen::Matrix3Xd a = local_connection(model, r, ws);
    const HeightFunction h = height_function(model, r, a, {}, ws);
    ASSERT_EQ(h.derivative_r1.cols(), 2) << name;
    const Eigen::Matrix3Xd stencil = stencil_derivative(model, r, 0, 1e-3, ws, &a);
    const double size = stencil.cwiseAbs().maxCoeff();
    ASSERT_GT(size, 1e-3) << name;
    EXPECT_LT((h.derivative_r1 - stencil).cwiseAbs().maxCoeff(), 1e-8 * size) << name;
  }
  const Model coulomb = preset("serpenoid-coulomb");
  MechanicsWorkspace ws;
  const Eigen::Vector2d r(2.0, 3.0);
  const Eigen::Matrix3Xd a = local_connection(coulomb, r, ws);
  EXPECT_EQ(height_function(coulomb, r, a, {}, ws).derivative_r1.size(), 0);
}

TEST(Connection, ARowsExtrapolatedStartsNeedAboutOneNewtonStep) {
  // From the quintic through the last three points' A and ∂A/∂r₁, most of a 101-point row's
  // connection solves converge after one Newton step (measured 1.20 a solve on these five rows;
  // from linear extrapolation 2.07); each row's first points start farther away.
  const Model model = preset("serpenoid-granular");
  ConnectionOptions options;
  options.linearity_directions = 0;
  const Field field = compute_field(model, FieldGrid{{-8.0, 8.0}, {-8.0, 8.0}, 101, 5}, options);
  ASSERT_EQ(field.stats.solves, 2 * 5 * 101);
  EXPECT_LT(static_cast<double>(field.stats.iterations) / static_cast<double>(field.stats.solves),
            1.3);
}

TEST(Connection, TheDiagnosticOnTheConnectionsStateRefusesAnotherShapes) {
  const Model model = preset("serpenoid-granular");
  const Eigen::Vector2d r(2.0, 3.0);
  MechanicsWorkspace ws;
  const Eigen::Matrix3Xd a = local_connection(model, r, ws);
  const double at_state = linearity_error_at_state(model, r, a, {}, ws);
  EXPECT_GT(at_state, 1e-3);
  EXPECT_EQ(at_state, linearity_error(model, r, a, {}, ws));
  height_function(model, r, a, {}, ws);  // leaves the state of a shifted shape
  EXPECT_THROW(linearity_error_at_state(model, r, a, {}, ws), std::invalid_argument);
}

TEST(Connection, ALinearModelsExteriorDerivativeIsExact) {
  // dA of a limbless linear model is implicit differentiation of K A + C = 0 (no stencil): a
  // six-point stencil of A with step 1e-3 (error ~1e-15) agrees to 1e-10 of |dA|, which the old
  // central differences with h = 1e-4 (error ~1e-8) would miss. Every body frame: the link
  // centre, a material point, the centre of mass, the minimum-perturbation frame's offset (its
  // bicubic pieces are smooth within a cell: the shapes and stencils stay off the grid lines).
  const std::vector<std::pair<std::string, std::vector<std::string>>> models = {
      {"purcell-viscous", {}},
      {"purcell-viscous", {"body.frame=\"material-point\"", "body.frame_s=0.2"}},
      {"purcell-viscous", {"body.frame=\"com-mean\"", "substrate.drag_ratio=3"}},
      {"serpenoid-viscous", {}},
      {"serpenoid-viscous", {"body.elements=16", "body.points_per_element=3"}},
      {"serpenoid-viscous", {"body.frame=\"minimum-perturbation\""}},
  };
  for (const auto& [name, overrides] : models) {
    const Model model = preset(name, overrides);
    const double scale = name == "purcell-viscous" ? 0.25 : 1.0;
    MechanicsWorkspace ws;
    for (const Eigen::Vector2d& unit :
         {Eigen::Vector2d(2.1, 2.9), Eigen::Vector2d(-1.15, 0.55), Eigen::Vector2d(0.05, -0.1)}) {
      const Eigen::Vector2d r = scale * unit;
      const Eigen::Matrix3Xd a = local_connection(model, r, ws);
      const HeightFunction h = height_function(model, r, a, {}, ws);
      const double step = 1e-3;
      auto column_derivative = [&](int column, int axis) {
        auto at = [&](double offset) {
          Eigen::Vector2d p = r;
          p(axis) += offset * step;
          MechanicsWorkspace other;
          return Eigen::Vector3d(local_connection(model, p, other).col(column));
        };
        return Eigen::Vector3d(
            (at(3) - 9 * at(2) + 45 * at(1) - 45 * at(-1) + 9 * at(-2) - at(-3)) / (60 * step));
      };
      const Eigen::Vector3d da = column_derivative(1, 0) - column_derivative(0, 1);
      const std::string where = name + " " + (overrides.empty() ? "" : overrides[0]) + " at r = (" +
                                std::to_string(r.x()) + ", " + std::to_string(r.y()) + ")";
      EXPECT_LT((h.exterior_derivative - da).cwiseAbs().maxCoeff(), 1e-10 * da.norm() + 1e-13)
          << where << "\n"
          << h.exterior_derivative.transpose() << "\n"
          << da.transpose();
      EXPECT_GT(da.norm(), 1e-3) << where;
      // Evaluated afresh (the workspace holding another shape) it is the same.
      MechanicsWorkspace fresh;
      local_connection(model, r + Eigen::Vector2d(0.1, 0.1), fresh);
      EXPECT_EQ(height_function(model, r, a, {}, fresh).total, h.total) << where;
    }
  }
}

TEST(Connection, AnOddModelNeedsOnlyTheForwardSolve) {
  // ξ(r, −e) = −ξ(r, e) for odd laws, so A_j = ξ(r, e_j); the asymmetric Coulomb law is not odd.
  const Eigen::Vector2d r(2.0, -3.0);
  MechanicsWorkspace ws;
  for (const char* name : {"serpenoid-granular", "lizard-kadwa"}) {
    const Model model = preset(name);
    ASSERT_TRUE(model.is_odd() && model.is_smooth()) << name;
    const auto a = local_connection(model, r, ws);
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d e = Eigen::Vector2d::Unit(j);
      const Eigen::Vector3d forward = body_velocity(model, r, e, ws).vector();
      const Eigen::Vector3d backward = body_velocity(model, r, -e, ws).vector();
      EXPECT_LT((forward + backward).cwiseAbs().maxCoeff(), 1e-9 * forward.norm()) << name;
      EXPECT_LT((a.col(j) - forward).cwiseAbs().maxCoeff(), 1e-9 * forward.norm()) << name;
    }
  }
  const Model asymmetric = preset("serpenoid-coulomb");
  EXPECT_FALSE(asymmetric.is_odd() || asymmetric.is_smooth());
  EXPECT_TRUE(preset("serpenoid-coulomb", {"substrate.mu_b=1"}).is_odd());
  const Eigen::Vector2d e(1.0, 0.0);
  const Eigen::Vector3d forward = body_velocity(asymmetric, r, e, ws).vector();
  const Eigen::Vector3d backward = body_velocity(asymmetric, r, -e, ws).vector();
  EXPECT_GT((forward + backward).norm(), 1e-3 * forward.norm());
}

}  // namespace
}  // namespace undulate::mechanics

namespace undulate::mechanics {
namespace {

// max over a 21 × 21 grid of |H − H_fine| relative to max |H_fine| (the worst of x, y, θ).
double height_error(const std::string& name, const std::string& quadrature, int elements) {
  const FieldGrid grid{{-8, 8}, {-8, 8}, 21, 21};
  ConnectionOptions options;
  options.linearity_directions = 0;
  auto field = [&](int n) {
    return compute_field(testing::preset(name, {"body.elements=" + std::to_string(n),
                                                "body.contact_quadrature=\"" + quadrature + "\""}),
                         grid, options);
  };
  const Field coarse = field(elements);
  const Field fine = field(4 * elements);
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    double error = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < fine.points.size(); ++k) {
      error = std::max(error,
                       std::abs(coarse.points[k].height.total(c) - fine.points[k].height.total(c)));
      scale = std::max(scale, std::abs(fine.points[k].height.total(c)));
    }
    worst = std::max(worst, error / scale);
  }
  return worst;
}

// Issue 14: H at the default 64 elements within 2 % of a 4× finer field under both
// rate-independent laws; the one-point rule is not (docs/mechanics.md "Quadrature of the trunk").
TEST(Connection, ExactSegmentsConvergeTheHeightFunctionOfRateIndependentLaws) {
  for (const char* name : {"serpenoid-granular", "serpenoid-coulomb"}) {
    const double exact = height_error(name, "split-segments", 64);
    const double points = height_error(name, "points", 64);
    EXPECT_LT(exact, 0.02) << name;
    EXPECT_GT(points, 0.05) << name << ": points " << points;
  }
}

}  // namespace
}  // namespace undulate::mechanics
