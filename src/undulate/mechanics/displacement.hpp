#pragma once

#include <optional>

#include <Eigen/Core>

#include "undulate/core/lie_integrator.hpp"
#include "undulate/core/se2.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/gait.hpp"
#include "undulate/mechanics/model.hpp"

namespace undulate::mechanics {

struct GaitOptions {
  LieIntegrationOptions integration{LieScheme::magnus4, 1000};
  /// Also integrate with half the steps and report |g_N − g_{N/2}|/(2^p − 1) as the error.
  bool estimate_error = true;
  /// Quadrature of ∬H over the loop's cone from its centre: Gauss–Legendre radially, periodic
  /// trapezoid in phase.
  int stokes_radial = 12;
  int stokes_angular = 96;
  ConnectionOptions connection;
};

/// Net displacement over one cycle in the body frame at the cycle's start (science.md §5).
struct GaitDisplacement {
  /// Integration of ġ = g·ξ̂ with the full (nonlinear) ξ(r, ṙ).
  Pose exact;
  /// The same integration with ξ = A(r)ṙ.
  Pose linear;
  /// ∬H dr₁dr₂ over the enclosed region (2-D shapes only), components (x, y, θ).
  std::optional<Eigen::Vector3d> stokes;
  /// Estimated error of `exact` (max over x, y, θ), from step halving.
  double exact_error_estimate = 0.0;
  SolverStats stats;
};

GaitDisplacement gait_displacement(const Model& model, const FourierGait& gait,
                                   const GaitOptions& options, MechanicsWorkspace& workspace);

/// ∬ H over the region a 2-D loop encloses (weighted by winding number), with H = dA + [A₁, A₂].
Eigen::Vector3d stokes_estimate(const Model& model, const FourierGait& gait,
                                const GaitOptions& options, MechanicsWorkspace& workspace);

}  // namespace undulate::mechanics
