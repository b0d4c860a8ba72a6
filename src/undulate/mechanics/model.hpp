#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/body.hpp"
#include "undulate/mechanics/contact.hpp"
#include "undulate/mechanics/force_law.hpp"
#include "undulate/mechanics/solver.hpp"

namespace undulate::mechanics {

/// Default shape-space window of a model, used by `undulate field` unless overridden.
struct FieldWindow {
  std::array<double, 2> r1{-1.0, 1.0};
  std::array<double, 2> r2{-1.0, 1.0};
  int points = 51;
};

/// A locomotor model, a pure description: a body whose trunk rests on a substrate with force law
/// `law`, optional limbs with their own law, contact rule and weight share, and solver settings
/// (docs/mechanics.md). Reading one from a file is the model-file layer's job (undulate/models).
struct Model {
  std::string name;
  Body body;
  /// The substrate's law on the trunk.
  ForceLaw law;
  /// How the trunk's contact force is integrated under a nonlinear law: exactly along each
  /// straight segment (converged maps of A and H), or at the segments' Gauss points (cheaper;
  /// gait displacements agree to about 0.15 %).
  /// `automatic`: split segments for fields, points for gaits and sweeps (docs/mechanics.md
  /// "Quadrature of the trunk"). Linear laws always use the Gauss points (exact for them).
  enum class TrunkQuadrature { automatic, split_segments, points };
  TrunkQuadrature trunk_quadrature = TrunkQuadrature::automatic;
  /// No legs: a limbless body, the trunk carrying all the weight.
  Limbs limbs;
  SolverOptions solver;
  FieldWindow field;
  /// Unit of the shape coordinates: "rad" (joint angles) or "1/BL" (curvature amplitudes).
  std::string shape_unit;

  /// Linear when every contact group's law is (then A = −K⁻¹C exactly).
  bool is_linear() const;
  /// Odd when every group's law is (docs/mechanics.md "Connection, height function, linearity"):
  /// contact never depends on the velocity, so then ξ(r, −ṙ) = −ξ(r, ṙ) exactly.
  bool is_odd() const;
  /// Smooth when every group's law is differentiable in the velocity.
  bool is_smooth() const;
  /// Whether the trunk is integrated along split segments (a nonlinear trunk law and
  /// `split_segments`; `automatic` counts as points until resolved).
  bool splits_segments() const;
};

/// The model with an `automatic` trunk quadrature replaced by `choice`.
Model resolve_quadrature(const Model& model, Model::TrunkQuadrature choice);

/// Scratch space reused across evaluations on one thread (Pinocchio-style model/data split).
struct MechanicsWorkspace {
  BodyState body;
  /// c_i per leg at the last evaluated shape.
  Eigen::VectorXd contact;
  ContactState contacts;
  /// The shape and phase `body`, `contact` and `contacts` were last evaluated at (empty while
  /// none, or after a failed evaluation).
  Eigen::VectorXd evaluated_shape;
  std::optional<double> evaluated_phase;
  SolverStats stats;
  /// ∂F/∂ξ and the ForceLinearisation at each column's solution from the last local_connection
  /// of a nonlinear odd model (empty otherwise), with the shape and connection they belong to:
  /// height_function reuses them when those are its own arguments.
  struct ColumnSolutions {
    Eigen::VectorXd shape;
    Eigen::Matrix3Xd connection;
    std::vector<Eigen::Matrix3d> stiffness;
    std::vector<ForceLinearisation> linearisation;
  } column_solutions;
};

/// Evaluates the body, the legs' contact values and every contact group at shape r (and gait
/// phase fraction `phase` ∈ [0, 1), which contact schedules need) into `workspace`.
void evaluate_contacts(const Model& model, const Eigen::VectorXd& r, std::optional<double> phase,
                       MechanicsWorkspace& workspace);

/// Whether `workspace` holds the phase-free state of shape r.
bool holds_shape(const MechanicsWorkspace& workspace, const Eigen::VectorXd& r);

/// Whether the model tips over at the shape last evaluated into `workspace` (science.md §2.4);
/// false for a limbless model.
bool tips_over(const Model& model, const MechanicsWorkspace& workspace);

}  // namespace undulate::mechanics
