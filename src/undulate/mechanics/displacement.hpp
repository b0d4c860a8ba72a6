#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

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
  /// Called after each integration step and each phase column of the Stokes quadrature, from
  /// the calling thread (progress); gait_work() is the total count.
  std::function<void()> on_work;
};

/// How many times gait_displacement calls `options.on_work` for this model and gait.
std::size_t gait_work(const Model& model, const FourierGait& gait, const GaitOptions& options);

/// Net displacement over one cycle in the body frame at the cycle's start (science.md §5).
struct GaitDisplacement {
  /// Integration of ġ = g·ξ̂ with the full (nonlinear) ξ(r, ṙ).
  Pose exact;
  /// The same integration with ξ = A(r)ṙ.
  Pose linear;
  /// ∬H dr₁dr₂ over the enclosed region (2-D shapes with shape-dependent contact only),
  /// components (x, y, θ).
  std::optional<Eigen::Vector3d> stokes;
  /// Why `stokes` is absent, when it is.
  std::string stokes_unavailable;
  /// Share of the cycle's phase during which the pose tips over (science.md §2.4).
  double tipover_fraction = 0.0;
  /// Estimated error of `exact` (max over x, y, θ), from step halving.
  double exact_error_estimate = 0.0;
  SolverStats stats;
};

/// The contact state along a loop at `samples` + 1 equally spaced phases φ = 0 … 2π.
struct LoopContacts {
  std::vector<double> phase;
  /// c_i per leg (Model::limbs order) at each phase.
  std::vector<Eigen::VectorXd> contact;
  std::vector<bool> tipover;
};
LoopContacts loop_contacts(const Model& model, const FourierGait& gait, int samples,
                           MechanicsWorkspace& workspace);

/// Share of the phase during which the pose tips over, sampled at `samples` equally spaced phases.
double tipover_fraction(const Model& model, const FourierGait& gait, int samples,
                        MechanicsWorkspace& workspace);

/// GaitDisplacement::exact alone: ġ = g·ξ̂ with the nonlinear ξ(r, ṙ) over one cycle.
Pose exact_displacement(const Model& model, const FourierGait& gait,
                        const LieIntegrationOptions& integration, MechanicsWorkspace& workspace);

GaitDisplacement gait_displacement(const Model& model, const FourierGait& gait,
                                   const GaitOptions& options, MechanicsWorkspace& workspace);

/// ∬ H over the region a 2-D loop encloses (weighted by winding number), with H = dA + [A₁, A₂].
Eigen::Vector3d stokes_estimate(const Model& model, const FourierGait& gait,
                                const GaitOptions& options, MechanicsWorkspace& workspace);

}  // namespace undulate::mechanics
