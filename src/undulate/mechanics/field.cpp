#include "undulate/mechanics/field.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/linear_connection.hpp"
#include "undulate/mechanics/vector_isa.hpp"

namespace undulate::mechanics {
namespace {

// Whether every column's force balance at the last local_connection was well conditioned,
// κ(∂F/∂ξ) ≤ 1e3, so that the solution moves smoothly along the row and an extrapolated start
// for the next point is O(h²) from it (robot-nobelly's sliding feet reach κ ≈ 1e4 at its
// regulariser and 1e10 at 1e-6, docs/claims.md C4; serpenoid-granular stays below 122,
// lizard-kadwa mostly below 1e3). Only odd nonlinear models keep their stiffness, so only they
// extrapolate.
bool well_conditioned(const MechanicsWorkspace& workspace) {
  const auto& stiffness = workspace.column_solutions.stiffness;
  return !stiffness.empty() &&
         std::all_of(stiffness.begin(), stiffness.end(), [](const Eigen::Matrix3d& k) {
           // σ² are the eigenvalues of KᵀK, in closed form rather than by a 3 × 3 SVD's
           // iterations; κ ≤ 1e3 is κ² ≤ 1e6, well within their precision.
           Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
           solver.computeDirect(k.transpose() * k, Eigen::EigenvaluesOnly);
           const Eigen::Vector3d sigma2 = solver.eigenvalues();  // ascending
           return sigma2(0) > 0.0 && sigma2(2) <= 1e6 * sigma2(0);
         });
}

// Where a row's connection solves start: the last point's A, or, after a well-conditioned point,
// A extrapolated from the last points: by the polynomial through their A and ∂A/∂r₁ where the
// height function gave them (the last three: quintic, O(h⁶) from the solution; two: cubic,
// O(h⁴)), else linearly from the last two (O(h²)); solved again from the last A if that start
// does not converge (the failed attempt is not in the solver statistics, which describe A's
// solves). Where the next point is ill-conditioned its A depends on the start, to about κ times
// the force tolerance, whichever start it gets (docs/claims.md C4).
struct ConnectionStart {
  // A at the last three points, the last first, and h ∂A/∂r₁ there (h the row's step), or empty.
  std::array<Eigen::Matrix3Xd, 3> connection, slope;
  bool extrapolate = false;

  void clear() {
    for (int k = 0; k < 3; ++k) {
      connection[k].resize(3, 0);
      slope[k].resize(3, 0);
    }
    extrapolate = false;
  }
  // The next point's connection has been solved: shift the history (its slope comes later).
  void push(const Eigen::Matrix3Xd& a) {
    for (int k = 2; k > 0; --k) {
      connection[k] = std::move(connection[k - 1]);
      slope[k] = std::move(slope[k - 1]);
    }
    connection[0] = a;
    slope[0].resize(3, 0);
  }
  bool has(int points) const {
    for (int k = 0; k < points; ++k) {
      if (connection[k].size() == 0 || slope[k].size() == 0) return false;
    }
    return true;
  }
  Eigen::Matrix3Xd hint() const {
    const auto& a = connection;
    const auto& d = slope;
    // Hermite interpolants on the last points' r, evaluated one step on.
    if (has(3)) {
      return 10.0 * a[2] + 9.0 * a[1] - 18.0 * a[0] + 3.0 * d[2] + 18.0 * d[1] + 9.0 * d[0];
    }
    if (has(2)) return 5.0 * a[1] - 4.0 * a[0] + 2.0 * d[1] + 4.0 * d[0];
    return 2.0 * a[0] - a[1];
  }
};

Eigen::Matrix3Xd row_connection(const Model& model, const Eigen::Vector2d& r,
                                MechanicsWorkspace& workspace, ConnectionStart& start) {
  const Eigen::Matrix3Xd* last = start.connection[0].size() != 0 ? &start.connection[0] : nullptr;
  Eigen::Matrix3Xd a;
  bool solved = false;
  if (start.extrapolate) {
    const Eigen::Matrix3Xd hint = start.hint();
    const SolverStats used = workspace.stats;
    try {
      a = local_connection(model, r, workspace, &hint);
      solved = true;
    } catch (const ComputationError&) {
      workspace.stats = used;  // the start that failed is not counted
    }
  }
  if (!solved) a = local_connection(model, r, workspace, last);
  start.extrapolate = last != nullptr && well_conditioned(workspace);
  start.push(a);
  return a;
}

}  // namespace

Eigen::Vector2d FieldGrid::shape(int index) const {
  const int i = index % points1;
  const int j = index / points1;
  auto coordinate = [](const std::array<double, 2>& range, int k, int n) {
    return range[0] + (range[1] - range[0]) * k / (n - 1);
  };
  return {coordinate(r1, i, points1), coordinate(r2, j, points2)};
}

namespace {

// The model a field is computed with, once the model and grid pass compute_field's checks.
Model field_model(const Model& described, const FieldGrid& grid) {
  // Maps are differentiated: they get the smooth quadrature unless the model chose one.
  Model model = resolve_quadrature(described, Model::TrunkQuadrature::split_segments);
  if (model.body.shape_dim() != 2) {
    throw InputError(model.name + ": a field needs a 2-D shape space, the model has " +
                     std::to_string(model.body.shape_dim()) + " shape coordinates");
  }
  if (model.limbs.depends_on_phase()) {
    throw InputError(model.name +
                     ": the contact schedule depends on the gait's phase, so the model has no "
                     "field; use a shape rule (girdle-phase or half-plane)");
  }
  if (grid.points1 < 2 || grid.points2 < 2) {
    throw std::invalid_argument("a field grid needs at least 2 points per axis, got " +
                                std::to_string(grid.points1) + " x " +
                                std::to_string(grid.points2));
  }
  if (!(std::isfinite(grid.r1[0]) && std::isfinite(grid.r1[1]) && std::isfinite(grid.r2[0]) &&
        std::isfinite(grid.r2[1]) && grid.r1[0] < grid.r1[1] && grid.r2[0] < grid.r2[1])) {
    throw std::invalid_argument("a field grid needs finite ranges with lower < upper");
  }
  if (!std::isfinite((grid.r1[1] - grid.r1[0]) * (grid.points1 - 1)) ||
      !std::isfinite((grid.r2[1] - grid.r2[0]) * (grid.points2 - 1))) {
    throw std::invalid_argument("a field grid's range is too wide to divide into its points");
  }
  return model;
}

// A row's solver counts and its first failed point (FieldRow less its points).
struct RowOutcome {
  SolverStats stats;
  int failed_point = -1;
  std::string failure;
};

// The checks and summaries of a field whose points are in place, its rows' outcomes in row
// order: assemble_field's.
void finish_field(const Model& model, Field& field, const std::vector<RowOutcome>& rows) {
  for (const RowOutcome& row : rows) {
    if (row.failed_point >= 0) throw ComputationError(row.failure);
  }
  for (const RowOutcome& row : rows) field.stats.merge(row.stats);
  for (const auto& point : field.points) {
    if (!point.connection.allFinite() || !point.height.total.allFinite()) {
      throw ComputationError(model.name +
                             ": the connection or height function is not finite at "
                             "shape r = (" +
                             format_number(point.shape.x()) + ", " +
                             format_number(point.shape.y()) + ")");
    }
  }
  for (const auto& point : field.points) {
    if (point.linearity_error > field.worst_linearity_error) {
      field.worst_linearity_error = point.linearity_error;
      field.worst_linearity_shape = point.shape;
    }
  }
}

// Row `row` of the field of a model LinearConnection evaluates: the points field_row's loop would
// give (its connection solves and height function are exact linear algebra, its linearity
// diagnostic zero), counted as one linear solve each.
void linear_field_row(const Model& model, const FieldGrid& grid, int row,
                      const std::function<void()>& on_point, std::span<FieldPoint> points,
                      RowOutcome& out) {
  const LinearConnection connection(model);
  LinearConnection::Workspace scratch;
  SolverSummary solve;
  solve.converged = true;
  solve.reason = StopReason::linear_solve;
  // Kept here until the row is done: the rows sit side by side, filled by different threads.
  SolverStats stats;
  for (int i = 0; i < grid.points1; ++i) {
    FieldPoint& point = points[static_cast<std::size_t>(i)];
    point.shape = grid.shape(row * grid.points1 + i);
    try {
      connection.evaluate(point.shape, scratch, point.connection, point.height);
      stats.add(solve);
      if (!point.connection.allFinite()) {
        require_finite_connection(model, point.shape, point.connection);
      }
      point.collision = self_collides(scratch.nodes, scratch.heading);
    } catch (const std::exception& error) {  // as field_row's
      if (out.failed_point < 0) {
        out.failed_point = i;
        out.failure = error.what();
      }
    }
    if (on_point) on_point();
  }
  out.stats = stats;
}

// Row `row` of the field of field_model's model into `points` (grid.points1 of them).
void field_row(const Model& model, const FieldGrid& grid, int row, const ConnectionOptions& options,
               MechanicsWorkspace& workspace, const std::function<void()>& on_point,
               std::span<FieldPoint> points, RowOutcome& out) {
  UNDULATE_ASSERT(points.size() == static_cast<std::size_t>(grid.points1),
                  "field_row: a row's points are not the grid's row");
  out = RowOutcome{};
  if (LinearConnection::supports(model)) {
    linear_field_row(model, grid, row, on_point, points, out);
    return;
  }
  const bool exact_height = model.is_linear() && model.limbs.empty();
  const double row_step = (grid.r1[1] - grid.r1[0]) / (grid.points1 - 1);
  workspace.stats = SolverStats{};
  // Each point's solves warm-started from its predecessors' (A as row_connection says, the
  // linearity diagnostic's directions as LinearityWarmStart says).
  ConnectionStart start;
  LinearityWarmStart directions;
  for (int i = 0; i < grid.points1; ++i) {
    FieldPoint& point = points[static_cast<std::size_t>(i)];
    point.shape = grid.shape(row * grid.points1 + i);
    try {
      const Eigen::Matrix3Xd a = row_connection(model, point.shape, workspace, start);
      require_finite_connection(model, point.shape, a);
      point.connection = a;
      point.contact = workspace.contact;
      point.tipover = tips_over(model, workspace);
      point.collision = self_collides(workspace.body);
      // The diagnostic, and a limbless linear model's H, need only the contact state
      // local_connection left.
      point.linearity_error =
          linearity_error_at_state(model, point.shape, a, options, workspace, &directions);
      point.height = exact_height ? linear_height_function(workspace.contacts, a)
                                  : height_function(model, point.shape, a, options, workspace);
      if (point.height.derivative_r1.size() != 0) {
        start.slope[0] = row_step * point.height.derivative_r1;
      }
    } catch (const std::exception& error) {  // any, so that rows fail alike wherever they run
      if (out.failed_point < 0) {
        out.failed_point = i;
        out.failure = error.what();
      }
      start.clear();
      directions.clear();
    }
    if (on_point) on_point();
  }
  out.stats = workspace.stats;
}

}  // namespace

Field compute_field(const Model& described, const FieldGrid& grid, const ConnectionOptions& options,
                    const std::function<void()>& on_point) {
  const Model model = field_model(described, grid);
  vector_isa();  // InputError for an unusable UNDULATE_VECTOR_ISA, before the threads start
  // Each row computed into its place among the field's points, allocated from this thread's heap,
  // which a process may back with huge pages (cli's grow_heap_in_huge_pages) where the threads'
  // own heaps fault in page by page.
  Field field;
  field.grid = grid;
  field.points.resize(static_cast<std::size_t>(grid.size()));
  std::vector<RowOutcome> rows(static_cast<std::size_t>(grid.points2));
  const auto n1 = static_cast<std::size_t>(grid.points1);
  // An exception thrown by `on_point` (a caller's cancellation) stops the field: the remaining
  // points are skipped and it is rethrown once the threads have joined.
  std::mutex mutex;
  std::exception_ptr stopped;
  std::atomic<bool> stopping = false;
  struct Stopping {};
  const std::function<void()> point_done = [&] {
    if (stopping.load(std::memory_order_relaxed)) throw Stopping{};
    if (on_point) on_point();
  };
#pragma omp parallel
  {
    MechanicsWorkspace workspace;
#pragma omp for schedule(dynamic, 1)
    for (int row = 0; row < grid.points2; ++row) {
      if (stopping.load(std::memory_order_relaxed)) continue;
      try {
        field_row(model, grid, row, options, workspace, point_done,
                  std::span(field.points).subspan(static_cast<std::size_t>(row) * n1, n1),
                  rows[static_cast<std::size_t>(row)]);
      } catch (const Stopping&) {
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!stopped) stopped = std::current_exception();
        stopping = true;
      }
    }
  }
  if (stopped) std::rethrow_exception(stopped);
  finish_field(model, field, rows);
  return field;
}

void check_field(const Model& model, const FieldGrid& grid) {
  field_model(model, grid);
}

FieldRow compute_field_row(const Model& described, const FieldGrid& grid, int row,
                           const ConnectionOptions& options, MechanicsWorkspace& workspace,
                           const std::function<void()>& on_point) {
  const Model model = field_model(described, grid);
  if (row < 0 || row >= grid.points2) {
    throw std::invalid_argument("compute_field_row: row " + std::to_string(row) +
                                " is outside the grid's " + std::to_string(grid.points2) + " rows");
  }
  FieldRow out;
  out.points.resize(static_cast<std::size_t>(grid.points1));
  RowOutcome outcome;
  field_row(model, grid, row, options, workspace, on_point, out.points, outcome);
  out.stats = outcome.stats;
  out.failed_point = outcome.failed_point;
  out.failure = std::move(outcome.failure);
  return out;
}

Field assemble_field(const Model& model, const FieldGrid& grid, std::vector<FieldRow> rows) {
  if (grid.points1 < 1 || rows.size() != static_cast<std::size_t>(grid.points2) ||
      std::any_of(rows.begin(), rows.end(), [&](const FieldRow& row) {
        return row.points.size() != static_cast<std::size_t>(grid.points1);
      })) {
    throw std::invalid_argument("assemble_field: the rows do not make up the " +
                                std::to_string(grid.points1) + " x " +
                                std::to_string(grid.points2) + " grid");
  }
  Field field;
  field.grid = grid;
  field.points.reserve(static_cast<std::size_t>(grid.size()));
  std::vector<RowOutcome> outcomes;
  outcomes.reserve(rows.size());
  for (FieldRow& row : rows) {
    for (FieldPoint& point : row.points) field.points.push_back(std::move(point));
    outcomes.push_back({row.stats, row.failed_point, std::move(row.failure)});
  }
  finish_field(model, field, outcomes);
  return field;
}

DiscretisationError discretisation_error(const Model& model, const Model& refined,
                                         const FieldGrid& grid, int points_per_axis) {
  if (points_per_axis < 2) {
    throw std::invalid_argument("discretisation_error: points_per_axis must be at least 2");
  }
  const FieldGrid subgrid{grid.r1, grid.r2, std::min(points_per_axis, grid.points1),
                          std::min(points_per_axis, grid.points2)};
  ConnectionOptions options;
  options.linearity_directions = 0;
  const Field coarse = compute_field(model, subgrid, options);
  const Field fine = compute_field(refined, subgrid, options);
  DiscretisationError out;
  out.elements = model.body.segment_count();
  out.refined_elements = refined.body.segment_count();
  out.points = subgrid.size();
  Eigen::Matrix<double, 3, 2> connection_error = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector3d row_scale = Eigen::Vector3d::Zero(), height_scale = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < fine.points.size(); ++k) {
    const FieldPoint& c = coarse.points[k];
    const FieldPoint& f = fine.points[k];
    connection_error = connection_error.cwiseMax((c.connection - f.connection).cwiseAbs());
    row_scale = row_scale.cwiseMax(f.connection.cwiseAbs().rowwise().maxCoeff());
    out.height = out.height.cwiseMax((c.height.total - f.height.total).cwiseAbs());
    height_scale = height_scale.cwiseMax(f.height.total.cwiseAbs());
  }
  for (int i = 0; i < 3; ++i) {
    if (row_scale(i) > 0.0) {
      out.connection = std::max(out.connection, connection_error.row(i).maxCoeff() / row_scale(i));
    }
    out.height(i) = height_scale(i) > 0.0 ? out.height(i) / height_scale(i) : 0.0;
  }
  return out;
}

}  // namespace undulate::mechanics
