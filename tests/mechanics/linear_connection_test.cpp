#include "undulate/mechanics/linear_connection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "test_models.hpp"
#include "undulate/mechanics/field.hpp"

namespace undulate::mechanics {
namespace {

using testing::preset;

// The general path's A and H at r: local_connection and linear_height_function.
struct Reference {
  Eigen::Matrix<double, 3, 2> connection;
  HeightFunction height;
  BodyState body;
};

Reference reference(const Model& model, const Eigen::Vector2d& r) {
  MechanicsWorkspace workspace;
  Reference out;
  out.connection = local_connection(model, r, workspace);
  out.height = linear_height_function(workspace.contacts, out.connection);
  out.body = workspace.body;
  return out;
}

// Entry by entry to `relative` of the matrix's largest entry (its exact zeros, as at the straight
// shape, carry the others' rounding), and at least of 1e-3: these models' A and H are of order
// 0.01 to 1 away from the straight shape, where the bracket and H vanish.
void expect_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, double relative,
                 const std::string& what) {
  const double scale = std::max(expected.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), relative * scale) << what << "\nactual\n"
                                                                         << actual << "\nexpected\n"
                                                                         << expected;
}

// Random shapes over the model's field window, and the window's corners.
std::vector<Eigen::Vector2d> shapes(const Model& model, int count) {
  std::mt19937 generator(12345);
  std::uniform_real_distribution<double> r1(model.field.r1[0], model.field.r1[1]);
  std::uniform_real_distribution<double> r2(model.field.r2[0], model.field.r2[1]);
  std::vector<Eigen::Vector2d> out = {{model.field.r1[0], model.field.r2[0]},
                                      {model.field.r1[1], model.field.r2[1]},
                                      Eigen::Vector2d::Zero()};
  for (int k = 0; k < count; ++k) out.emplace_back(r1(generator), r2(generator));
  return out;
}

void expect_matches_general_path(const Model& model) {
  ASSERT_TRUE(LinearConnection::supports(model)) << model.name;
  for (const VectorIsa isa : {VectorIsa::baseline, VectorIsa::avx2_fma, VectorIsa::avx512}) {
    if (!supports(isa)) continue;
    SCOPED_TRACE(std::string(model.name) + ", " + name(isa));
    const LinearConnection kernel(model, isa);
    LinearConnection::Workspace workspace;
    for (const Eigen::Vector2d& r : shapes(model, 40)) {
      SCOPED_TRACE("r = " + format_shape(r));
      const Reference expected = reference(model, r);
      Eigen::Matrix<double, 3, 2> connection;
      HeightFunction height;
      kernel.evaluate(r, workspace, connection, height);
      // The sums run in another order (lanes), so they agree to rounding.
      expect_near(connection, expected.connection, 1e-13, "A");
      expect_near(height.exterior_derivative, expected.height.exterior_derivative, 1e-12, "dA");
      expect_near(height.bracket, expected.height.bracket, 1e-13, "bracket");
      expect_near(height.total, expected.height.total, 1e-12, "H");
      EXPECT_EQ(height.derivative_r1.size(), 0);
      expect_near(workspace.nodes.transpose(), expected.body.nodes.transpose(), 1e-14, "nodes");
      ASSERT_EQ(workspace.heading.size(), expected.body.heading.size());
      EXPECT_LE((workspace.heading - expected.body.heading).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_EQ(self_collides(workspace.nodes, workspace.heading), self_collides(expected.body));
    }
  }
}

TEST(LinearConnection, MatchesTheGeneralPathOnAContinuousBodyInTheCentreOfMassFrame) {
  expect_matches_general_path(preset("serpenoid-viscous"));
}

TEST(LinearConnection, MatchesTheGeneralPathOnALinkChainInALinkFrame) {
  // Two Gauss points a link; the frame at the middle link's centre.
  expect_matches_general_path(preset("purcell-viscous"));
}

TEST(LinearConnection, MatchesTheGeneralPathWhenTheLanesArePadded) {
  // 13 elements: the last lanes of the segments and points, and the centre-of-mass means, run
  // past the body; with one point and with two an element.
  expect_matches_general_path(preset("serpenoid-viscous", {"body.elements=13"}));
  expect_matches_general_path(
      preset("serpenoid-viscous", {"body.elements=13", "body.points_per_element=2"}));
}

TEST(LinearConnection, MatchesTheGeneralPathWithSeveralPointsAnElementAndAMaterialPointFrame) {
  // 13 elements (not a multiple of the lanes), 3 points each, the frame at s = 0.3, k = 5.
  expect_matches_general_path(
      preset("serpenoid-viscous",
             {"body.elements=13", "body.points_per_element=3", "body.frame=\"material-point\"",
              "body.frame_s=0.3", "substrate.drag_ratio=5"}));
}

TEST(LinearConnection, FieldsTakeItAndAgreeWithTheGeneralPathPointByPoint) {
  // compute_field's points are the kernel's, bit for bit, and so the general path's to rounding.
  const Model model = preset("purcell-viscous");
  const FieldGrid grid{model.field.r1, model.field.r2, 7, 5};
  const Field field = compute_field(model, grid, ConnectionOptions{});
  ASSERT_EQ(field.points.size(), 35u);
  EXPECT_EQ(field.stats.solves, 35);
  EXPECT_EQ(field.stats.failures, 0);
  const LinearConnection kernel(model);
  LinearConnection::Workspace workspace;
  for (const FieldPoint& point : field.points) {
    Eigen::Matrix<double, 3, 2> connection;
    HeightFunction height;
    kernel.evaluate(point.shape, workspace, connection, height);
    EXPECT_EQ(point.connection, connection);
    EXPECT_EQ(point.height.total, height.total);
    const Reference expected = reference(model, point.shape);
    expect_near(point.connection, expected.connection, 1e-13, "A");
    expect_near(point.height.total, expected.height.total, 1e-12, "H");
    EXPECT_EQ(point.linearity_error, 0.0);
    EXPECT_FALSE(point.tipover);
    EXPECT_EQ(point.contact.size(), 0);
    EXPECT_EQ(point.collision, self_collides(expected.body));
  }
}

TEST(LinearConnection, FindsTheCrossingsOfACurledBody) {
  // A serpenoid curled past a full turn crosses itself; one near straight does not.
  const Model model = preset("serpenoid-viscous");
  const LinearConnection kernel(model);
  LinearConnection::Workspace workspace;
  Eigen::Matrix<double, 3, 2> connection;
  HeightFunction height;
  kernel.evaluate(Eigen::Vector2d(0.0, 14.0), workspace, connection, height);
  EXPECT_TRUE(self_collides(workspace.nodes, workspace.heading));
  kernel.evaluate(Eigen::Vector2d(1.0, 1.0), workspace, connection, height);
  EXPECT_FALSE(self_collides(workspace.nodes, workspace.heading));
}

TEST(LinearConnection, TakesOnlyLimblessLinearModelsInAFrameWithoutOffset) {
  EXPECT_TRUE(LinearConnection::supports(preset("serpenoid-viscous")));
  EXPECT_FALSE(LinearConnection::supports(preset("serpenoid-granular")));
  // Legs on a viscous trunk; three shape coordinates.
  EXPECT_FALSE(LinearConnection::supports(preset("lizard-kadwa", {"substrate.law=\"viscous\""})));
  EXPECT_FALSE(LinearConnection::supports(
      preset("purcell-viscous", {"body.links=4", "body.lengths=[1, 1, 1, 1]"})));
  Model offset = preset("serpenoid-viscous");
  struct Shifted : FrameOffset {
    void evaluate(const Eigen::VectorXd& r, Eigen::Vector3d& h,
                  Eigen::Matrix3Xd& jacobian) const override {
      h = Eigen::Vector3d(0.1, 0.0, 0.0);
      jacobian = Eigen::Matrix3Xd::Zero(3, r.size());
    }
  };
  BodyFrame frame = offset.body.frame();
  frame.offset = std::make_shared<Shifted>();
  offset.body = offset.body.with_frame(frame);
  EXPECT_FALSE(LinearConnection::supports(offset));
  EXPECT_THROW(LinearConnection{preset("serpenoid-granular")}, std::invalid_argument);
  EXPECT_THROW(LinearConnection{offset}, std::invalid_argument);
}

TEST(LinearConnection, FindsGlibcsVectorFunctions) {
#if defined(__x86_64__) && defined(__GLIBC__)
  // Else the AVX copies would take the scalar cos and sin, still within the tests' tolerances.
  EXPECT_TRUE(LinearConnection::has_vector_functions());
#else
  GTEST_SKIP() << "libmvec is glibc's on x86-64";
#endif
}

TEST(LinearConnection, RefusesAShapeThatIsNotFinite) {
  const LinearConnection kernel(preset("serpenoid-viscous"));
  LinearConnection::Workspace workspace;
  Eigen::Matrix<double, 3, 2> connection;
  HeightFunction height;
  EXPECT_THROW(kernel.evaluate(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0),
                               workspace, connection, height),
               std::invalid_argument);
}

TEST(LinearConnection, RefusesACopyTheProcessorLacks) {
  if (supports(VectorIsa::avx512)) GTEST_SKIP() << "this processor has every copy";
  for (const VectorIsa isa : {VectorIsa::avx2_fma, VectorIsa::avx512}) {
    if (supports(isa)) continue;
    EXPECT_THROW(LinearConnection(preset("serpenoid-viscous"), isa), std::invalid_argument);
  }
}

TEST(SelfCollides, RefusesNodesThatDoNotMatchTheHeadings) {
  EXPECT_THROW(self_collides(Eigen::Matrix2Xd::Zero(2, 3), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace undulate::mechanics
