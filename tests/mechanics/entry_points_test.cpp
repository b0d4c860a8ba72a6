// Arguments a caller (the Python binding, another program) can pass wrongly: each of these was an
// UNDULATE_ASSERT that aborted the process; now std::invalid_argument names what was expected.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_models.hpp"
#include "undulate/core/error.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics/gait.hpp"

namespace undulate::mechanics {
namespace {

using ::testing::HasSubstr;
using testing::preset;

template <class F>
std::string invalid_argument_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no std::invalid_argument";
}

TEST(EntryPoints, FieldGridNeedsTwoPointsPerAxis) {
  const Model model = preset("purcell-viscous");
  FieldGrid grid;
  grid.points1 = 1;
  EXPECT_THAT(invalid_argument_of([&] { compute_field(model, grid, {}); }),
              HasSubstr("at least 2 points per axis, got 1 x 51"));
  grid.points1 = 3;
  grid.r1 = {1.0, -1.0};
  EXPECT_THAT(invalid_argument_of([&] { compute_field(model, grid, {}); }),
              HasSubstr("lower < upper"));
}

TEST(EntryPoints, ShapeOfTheWrongDimension) {
  const Model model = preset("purcell-viscous");
  MechanicsWorkspace ws;
  EXPECT_THAT(invalid_argument_of([&] { local_connection(model, Eigen::Vector3d::Zero(), ws); }),
              HasSubstr("shape r has 3 coordinates, the body has 2"));
  BodyState state;
  EXPECT_THAT(
      invalid_argument_of([&] { model.body.evaluate(Eigen::VectorXd::Zero(1), state, {}); }),
      HasSubstr("shape r has 1 coordinates"));
}

// A NaN shape, shape velocity or connection from a caller: refused, not answered with NaN.
TEST(EntryPoints, ShapesVelocitiesAndConnectionsMustBeFinite) {
  const Model model = preset("purcell-viscous");
  MechanicsWorkspace ws;
  const Eigen::Vector2d nan_shape(std::nan(""), 0.0), zero = Eigen::Vector2d::Zero();
  EXPECT_THAT(invalid_argument_of([&] { local_connection(model, nan_shape, ws); }),
              HasSubstr("shape r = (nan, 0) is not finite"));
  EXPECT_THAT(invalid_argument_of([&] { body_velocity(model, zero, nan_shape, ws); }),
              HasSubstr("the shape velocity needs 2 finite coordinates, got 2 not all finite"));
  EXPECT_THAT(invalid_argument_of([&] { body_velocity(model, zero, Eigen::Vector3d::Ones(), ws); }),
              HasSubstr("got 3"));
  Eigen::Matrix3Xd connection = local_connection(model, zero, ws);
  connection(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(invalid_argument_of([&] { height_function(model, zero, connection, {}, ws); }),
              HasSubstr("needs a finite connection"));
  Eigen::MatrixXd loop(2, 40);
  for (int k = 0; k < 40; ++k) loop.col(k) << std::cos(0.3 * k), std::sin(0.3 * k);
  loop(0, 7) = std::nan("");
  EXPECT_THROW(fit_measured_loop(loop, 2, "loop"), InputError);
}

TEST(EntryPoints, BodiesAndGaitsCheckTheirArguments) {
  EXPECT_THAT(invalid_argument_of([] {
                Body::link_chain({1.0, 1.0, 1.0}, Eigen::MatrixXd::Identity(3, 2), BodyFrame{}, 1);
              }),
              HasSubstr("one row per joint: got 3 links and 3 rows"));
  EXPECT_THAT(invalid_argument_of([] { Body::curvature_backbone({}, 8, BodyFrame{}); }),
              HasSubstr("at least 2 elements and 1 mode"));
  const Model model = preset("purcell-viscous");
  EXPECT_THAT(invalid_argument_of([&] { model.body.material_point(1.5, -1); }),
              HasSubstr("material point off the body"));
  EXPECT_THAT(invalid_argument_of([] {
                FourierGait(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(3, 1),
                            Eigen::MatrixXd::Zero(2, 1), "bad");
              }),
              HasSubstr("coefficients' shapes disagree"));
  const FourierGait line(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Zero(3, 1),
                         Eigen::MatrixXd::Zero(3, 1), "3-D");
  EXPECT_THAT(invalid_argument_of([&] { line.signed_area(); }), HasSubstr("needs a 2-D loop"));
}

TEST(EntryPoints, HeightFunctionNeedsATwoDimensionalConnection) {
  const Model model = preset("purcell-viscous");
  MechanicsWorkspace ws;
  const Eigen::Matrix3Xd three = Eigen::Matrix3Xd::Zero(3, 3);
  EXPECT_THAT(
      invalid_argument_of([&] { height_function(model, Eigen::Vector2d::Zero(), three, {}, ws); }),
      HasSubstr("needs a 2-D shape space"));
}

}  // namespace
}  // namespace undulate::mechanics
