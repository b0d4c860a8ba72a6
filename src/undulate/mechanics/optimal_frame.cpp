#include "undulate/mechanics/optimal_frame.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/connection.hpp"

namespace undulate::mechanics {

GridFrameOffset::GridFrameOffset(FieldGrid grid, Eigen::VectorXd x, Eigen::VectorXd y,
                                 Eigen::VectorXd theta)
    : grid_(grid), values_{std::move(x), std::move(y), std::move(theta)} {
  for (const auto& values : values_) {
    if (values.size() != grid_.size()) {
      throw InputError("a tabulated frame offset needs one value per grid node");
    }
  }
}

void GridFrameOffset::evaluate(const Eigen::VectorXd& r, Eigen::Vector3d& offset,
                               Eigen::Matrix3Xd& jacobian) const {
  if (r.size() != 2) throw InputError("a tabulated frame offset needs a 2-D shape");
  jacobian.resize(3, 2);
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector2d gradient;
    offset(c) = grid_interpolate(grid_, values_[static_cast<std::size_t>(c)], r, &gradient);
    jacobian.row(c) = gradient.transpose();
  }
}

ConnectionRows connection_rows(const Model& described, const FieldGrid& grid) {
  const Model model = resolve_quadrature(described, Model::TrunkQuadrature::split_segments);
  if (model.body.shape_dim() != 2) {
    throw InputError(model.name + ": the frame needs a 2-D shape space, the model has " +
                     std::to_string(model.body.shape_dim()) + " shape coordinates");
  }
  ConnectionRows rows;
  for (auto& row : rows) {
    row.u.setZero(grid.size());
    row.v.setZero(grid.size());
  }
  // One message slot per node: the first failure in grid order is reported.
  std::vector<std::string> failures(static_cast<std::size_t>(grid.size()));
#pragma omp parallel
  {
    MechanicsWorkspace workspace;
#pragma omp for schedule(dynamic, 8)
    for (int k = 0; k < grid.size(); ++k) {
      try {
        const Eigen::Matrix3Xd a = local_connection(model, grid.shape(k), workspace);
        for (std::size_t c = 0; c < 3; ++c) {
          rows[c].u(k) = a(static_cast<Eigen::Index>(c), 0);
          rows[c].v(k) = a(static_cast<Eigen::Index>(c), 1);
        }
      } catch (const std::exception& error) {  // none may leave the parallel loop
        failures[static_cast<std::size_t>(k)] = error.what();
      }
    }
  }
  for (const auto& failure : failures) {
    if (!failure.empty()) throw ComputationError(failure);
  }
  return rows;
}

std::shared_ptr<const GridFrameOffset> minimum_perturbation_offset(const FieldGrid& grid,
                                                                   const ConnectionRows& rows) {
  const Eigen::VectorXd theta = -neumann_potential(grid, rows[2]);
  const Eigen::ArrayXd c = theta.array().cos();
  const Eigen::ArrayXd s = theta.array().sin();
  // Ā = R(−β_θ)(A_x, A_y), component by component of the 1-form.
  const GridVectorField turned_x{(c * rows[0].u.array() + s * rows[1].u.array()).matrix(),
                                 (c * rows[0].v.array() + s * rows[1].v.array()).matrix()};
  const GridVectorField turned_y{(-s * rows[0].u.array() + c * rows[1].u.array()).matrix(),
                                 (-s * rows[0].v.array() + c * rows[1].v.array()).matrix()};
  const Eigen::ArrayXd bx = -neumann_potential(grid, turned_x).array();
  const Eigen::ArrayXd by = -neumann_potential(grid, turned_y).array();
  return std::make_shared<GridFrameOffset>(grid, (c * bx - s * by).matrix(),
                                           (s * bx + c * by).matrix(), theta);
}

Model minimum_perturbation_model(const Model& model, const FieldGrid& grid) {
  Model base = model;
  base.body = model.body.with_frame(BodyFrame{});
  BodyFrame frame;
  frame.offset = minimum_perturbation_offset(grid, connection_rows(base, grid));
  base.body = model.body.with_frame(std::move(frame));
  return base;
}

}  // namespace undulate::mechanics
