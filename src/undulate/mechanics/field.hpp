#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/model.hpp"

namespace undulate::mechanics {

/// A uniform grid over a 2-D shape space; point (i, j) is r = (r1[i], r2[j]).
struct FieldGrid {
  std::array<double, 2> r1{-1.0, 1.0};
  std::array<double, 2> r2{-1.0, 1.0};
  int points1 = 51;
  int points2 = 51;

  int size() const { return points1 * points2; }
  /// Index k = j·points1 + i (r1 varies fastest).
  Eigen::Vector2d shape(int index) const;
};

/// Connection and height function at one grid point.
struct FieldPoint {
  Eigen::Vector2d shape = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 3, 2> connection = Eigen::Matrix<double, 3, 2>::Zero();
  HeightFunction height;
  double linearity_error = 0.0;
  /// c_i of each leg (Model::limbs order) and whether the pose tips over (science.md §2.4).
  Eigen::VectorXd contact;
  bool tipover = false;
  /// Whether non-adjacent segments cross at this shape (links overlapping).
  bool collision = false;
};

struct Field {
  FieldGrid grid;
  std::vector<FieldPoint> points;
  SolverStats stats;
  double worst_linearity_error = 0.0;
  Eigen::Vector2d worst_linearity_shape = Eigen::Vector2d::Zero();
};

/// A(r), H(r) (with its dA and bracket parts) and the linearity diagnostic on every grid point, in
/// parallel on all cores, one row of the grid (fixed r₂) to a thread at a time; deterministic
/// (each row is computed as compute_field_row computes it alone). `on_point` is called once per
/// finished point from any thread (progress). A failed solve throws ComputationError naming the
/// shape (the first failing point in grid order); InputError for a model whose contact follows
/// the gait's phase (a schedule); std::invalid_argument for a grid with fewer than 2 points per
/// axis or an empty range. An exception thrown by `on_point` (e.g. a cancellation) stops the
/// field early and is rethrown.
Field compute_field(const Model& model, const FieldGrid& grid, const ConnectionOptions& options,
                    const std::function<void()>& on_point = {});

/// The checks of compute_field on the model and grid (the same exceptions), without computing.
void check_field(const Model& model, const FieldGrid& grid);

/// One row of a field's grid, r₂ = grid.shape(row · points1)₂ and r₁ ascending: its points, the
/// statistics of its solves, and its first failed point (its index in the row, −1 if none) with
/// the ComputationError's message (the failed point's values are left unset).
struct FieldRow {
  std::vector<FieldPoint> points;
  SolverStats stats;
  int failed_point = -1;
  std::string failure;
};

/// Row `row` (0 ≤ row < grid.points2) of compute_field, alone: each point's solves start from
/// the row's previous points, so that a row is the same bit for bit wherever and beside whichever
/// other rows it is computed (the tasks of an MPI job: mechanics_io/field_tasks.hpp).
/// `workspace` is scratch; `on_point` as compute_field's (its exceptions are passed on). Throws
/// as compute_field for the model and grid, std::invalid_argument for a row outside the grid.
FieldRow compute_field_row(const Model& model, const FieldGrid& grid, int row,
                           const ConnectionOptions& options, MechanicsWorkspace& workspace,
                           const std::function<void()>& on_point = {});

/// The field of `rows`, row j of `grid` at index j, as compute_field returns it: ComputationError
/// for the first failed point in grid order, or a point whose A or H is not finite;
/// std::invalid_argument if the rows do not make up the grid.
Field assemble_field(const Model& model, const FieldGrid& grid, std::vector<FieldRow> rows);

/// The discretisation error of a field's maps (docs/mechanics.md "Convergence diagnostic"): A and
/// H on a `points_per_axis`² subgrid spanning the field's window, computed with `model` and with
/// `refined` (the same model at a finer resolution, e.g. twice the elements), as
/// max |model − refined| over the subgrid relative to max |refined| there: for A the worst entry
/// relative to its row's largest, for H per component (x, y, θ).
struct DiscretisationError {
  int elements = 0;
  int refined_elements = 0;
  int points = 0;
  double connection = 0.0;
  Eigen::Vector3d height = Eigen::Vector3d::Zero();
};
DiscretisationError discretisation_error(const Model& model, const Model& refined,
                                         const FieldGrid& grid, int points_per_axis = 6);

}  // namespace undulate::mechanics
