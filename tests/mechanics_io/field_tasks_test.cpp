#include "undulate/mechanics_io/field_tasks.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

using mechanics::Field;
using mechanics::FieldGrid;
using mechanics::FieldPoint;
using mechanics::FieldRow;

// Bit for bit (every value here is finite, so == is identity).
void expect_same_point(const FieldPoint& a, const FieldPoint& b, const std::string& where) {
  EXPECT_EQ(a.shape, b.shape) << where;
  EXPECT_EQ(a.connection, b.connection) << where;
  EXPECT_EQ(a.height.total, b.height.total) << where;
  EXPECT_EQ(a.height.exterior_derivative, b.height.exterior_derivative) << where;
  EXPECT_EQ(a.height.bracket, b.height.bracket) << where;
  ASSERT_EQ(a.height.derivative_r1.cols(), b.height.derivative_r1.cols()) << where;
  EXPECT_EQ(a.height.derivative_r1, b.height.derivative_r1) << where;
  EXPECT_EQ(a.linearity_error, b.linearity_error) << where;
  ASSERT_EQ(a.contact.size(), b.contact.size()) << where;
  EXPECT_EQ(a.contact, b.contact) << where;
  EXPECT_EQ(a.tipover, b.tipover) << where;
  EXPECT_EQ(a.collision, b.collision) << where;
}

void expect_same_stats(const mechanics::SolverStats& a, const mechanics::SolverStats& b) {
  EXPECT_EQ(a.solves, b.solves);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.fallbacks, b.fallbacks);
  EXPECT_EQ(a.failures, b.failures);
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.worst_residual, b.worst_residual);
}

void expect_same_field(const Field& a, const Field& b, const std::string& name) {
  ASSERT_EQ(a.points.size(), b.points.size()) << name;
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    expect_same_point(a.points[k], b.points[k], name + " point " + std::to_string(k));
  }
  expect_same_stats(a.stats, b.stats);
  EXPECT_EQ(a.worst_linearity_error, b.worst_linearity_error) << name;
  EXPECT_EQ(a.worst_linearity_shape, b.worst_linearity_shape) << name;
}

const FieldGrid kGrid{{-6.0, 5.0}, {-4.0, 6.0}, 6, 4};

// Tasks run one at a time, last first, their results delivered as the bytes they return: an MPI
// job's order and traffic without MPI (io::local_tasks() takes mechanics::compute_field's path).
class ReversedTasks : public io::TaskRunner {
 public:
  bool collects() const override { return true; }
  void run(std::size_t count, const std::vector<bool>& skip, const Evaluate& evaluate,
           const Deliver& deliver) const override {
    for (std::size_t k = count; k-- > 0;) {
      if (skip.empty() || !skip[k]) deliver(k, evaluate(k));
    }
  }
};

// A limbed model (contact values, tip-over) and a limbless linear one (exact dA, no ∂A/∂r₁).
std::vector<mechanics::Model> models() {
  return {load_model("lizard-kadwa", {"body.elements=16"}),
          load_model("serpenoid-viscous", {"body.elements=16"})};
}

TEST(FieldTasks, RowsComputedAloneMakeTheField) {
  for (const mechanics::Model& model : models()) {
    const Field whole = mechanics::compute_field(model, kGrid, {});
    // The rows in reverse order on one workspace: what another rank or thread would compute.
    std::vector<FieldRow> rows(static_cast<std::size_t>(kGrid.points2));
    mechanics::MechanicsWorkspace workspace;
    for (int row = kGrid.points2 - 1; row >= 0; --row) {
      rows[static_cast<std::size_t>(row)] =
          mechanics::compute_field_row(model, kGrid, row, {}, workspace);
    }
    EXPECT_GT(rows[0].stats.solves, 0);
    expect_same_field(mechanics::assemble_field(model, kGrid, rows), whole, model.name);
    int points = 0;
    const Field tasks = compute_field(model, kGrid, {}, ReversedTasks(), [&] { ++points; });
    expect_same_field(tasks, whole, model.name + " as tasks");
    EXPECT_EQ(points, kGrid.size());
    expect_same_field(compute_field(model, kGrid, {}, io::local_tasks()), whole, model.name);
  }
}

TEST(FieldTasks, RowBytesGiveTheRowBitForBit) {
  for (const mechanics::Model& model : models()) {
    mechanics::MechanicsWorkspace workspace;
    FieldRow row = mechanics::compute_field_row(model, kGrid, 2, {}, workspace);
    // Every kind of value a point holds: the lizard's contact values and ∂A/∂r₁.
    const FieldPoint& point = row.points.front();
    EXPECT_EQ(point.contact.size(), model.limbs.empty() ? 0 : 4) << model.name;
    EXPECT_EQ(point.height.derivative_r1.cols(), model.limbs.empty() ? 0 : 2) << model.name;
    row.failed_point = 3;
    row.failure = "a failure, with its message";
    const std::string bytes = field_row_bytes(row);
    const FieldRow back = field_row_from_bytes(bytes);
    ASSERT_EQ(back.points.size(), row.points.size());
    for (std::size_t k = 0; k < row.points.size(); ++k) {
      expect_same_point(back.points[k], row.points[k], model.name);
    }
    expect_same_stats(back.stats, row.stats);
    EXPECT_EQ(back.failed_point, 3);
    EXPECT_EQ(back.failure, row.failure);
    EXPECT_THROW(field_row_from_bytes(bytes.substr(0, bytes.size() - 1)), ComputationError);
    EXPECT_THROW(field_row_from_bytes(bytes + "x"), ComputationError);
    EXPECT_THROW(field_row_from_bytes(std::string(8, '\xff')), ComputationError);
  }
}

TEST(FieldTasks, AFailedPointOrABadRowIsRefusedAlike) {
  // One Newton iteration cannot converge the lizard's solves: the first failing point in grid
  // order, named the same way by both.
  const mechanics::Model failing =
      load_model("lizard-kadwa", {"body.elements=16", "solver.max_iterations=1"});
  std::string serial, tasks;
  try {
    mechanics::compute_field(failing, kGrid, {});
  } catch (const ComputationError& error) {
    serial = error.what();
  }
  try {
    compute_field(failing, kGrid, {}, ReversedTasks());
  } catch (const ComputationError& error) {
    tasks = error.what();
  }
  EXPECT_NE(serial.find("did not converge at shape r = (-6, -4)"), std::string::npos) << serial;
  EXPECT_EQ(tasks, serial);

  const mechanics::Model model = models().back();
  mechanics::MechanicsWorkspace workspace;
  for (const int row : {-1, kGrid.points2}) {
    EXPECT_THROW(mechanics::compute_field_row(model, kGrid, row, {}, workspace),
                 std::invalid_argument);
  }
  const FieldGrid flat{{-1.0, 1.0}, {-1.0, 1.0}, 6, 1};
  EXPECT_THROW(compute_field(model, flat, {}, ReversedTasks()), std::invalid_argument);
  // The first failure in grid order (rows, then points), whichever row arrived first.
  std::vector<FieldRow> failed(static_cast<std::size_t>(kGrid.points2),
                               mechanics::compute_field_row(model, kGrid, 0, {}, workspace));
  failed[3].failed_point = 0;
  failed[3].failure = "the fourth row's first point";
  failed[1].failed_point = 4;
  failed[1].failure = "the second row's fifth point";
  try {
    mechanics::assemble_field(model, kGrid, failed);
    ADD_FAILURE() << "failed rows were assembled";
  } catch (const ComputationError& error) {
    EXPECT_STREQ(error.what(), "the second row's fifth point");
  }
  // A range whose points cannot be told apart in doubles.
  EXPECT_THROW(mechanics::compute_field(model, FieldGrid{{-1e308, 1e308}, {-1.0, 1.0}, 5, 5}, {}),
               std::invalid_argument);
  std::vector<FieldRow> rows{mechanics::compute_field_row(model, kGrid, 0, {}, workspace)};
  EXPECT_THROW(mechanics::assemble_field(model, kGrid, rows), std::invalid_argument);
  rows.resize(static_cast<std::size_t>(kGrid.points2), rows.front());
  rows.back().points.pop_back();
  EXPECT_THROW(mechanics::assemble_field(model, kGrid, rows), std::invalid_argument);
}

}  // namespace
}  // namespace undulate::mechanics_io
