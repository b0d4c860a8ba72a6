#pragma once

#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/model.hpp"
#include "undulate/mechanics/vector_isa.hpp"

namespace undulate::mechanics {

/// The exact connection and height function of a limbless body under a linear law, shape by
/// shape, with the body's points as arrays and the sums over them in vector lanes: A = −K⁻¹C and
/// dA = −K⁻¹ Σ ε_ij ∂_i(K A + C)_j (docs/mechanics.md "Connection, height function,
/// linearity"), the numbers of local_connection and linear_height_function for such a model to
/// rounding (the sums run in another order; tests hold A to 1e-13 of its largest entry, H to
/// 1e-12 of its own).
/// Immutable; evaluate() is thread-safe with one Workspace per thread.
class LinearConnection {
 public:
  /// Whether `model` is one this evaluates: a 2-D shape space, no limbs, a trunk law that is
  /// linear with a drag diagonal in the tangent frame, −w (α (v·t) t + β (v·n) n) (the viscous
  /// law), and a body frame without an offset.
  static bool supports(const Model& model);
  /// Whether glibc's vector cos and sin (libmvec) could be loaded: the AVX2 and AVX-512 copies use
  /// them, else the scalar ones (the baseline copy always does).
  static bool has_vector_functions();
  /// std::invalid_argument unless supports(model) and the processor supports `isa`; the default,
  /// vector_isa(), throws InputError for an unusable UNDULATE_VECTOR_ISA.
  explicit LinearConnection(const Model& model, VectorIsa isa = vector_isa());

  /// Scratch for one thread: the points' arrays, and the body's segment end points (head first)
  /// and headings in the body frame at the last shape evaluated (self_collides' input).
  struct Workspace {
    std::vector<double> arrays;
    Eigen::Matrix2Xd nodes;
    Eigen::VectorXd heading;
  };

  /// A(r) and H(r) at shape r; std::invalid_argument for a shape that is not finite.
  void evaluate(const Eigen::Vector2d& r, Workspace& workspace,
                Eigen::Matrix<double, 3, 2>& connection, HeightFunction& height) const;

  /// The body's points in lanes: each copy's lane count divides it.
  static constexpr int kLaneMultiple = 8;

  /// What the kernel reads, fixed by the model (public for the kernel's copies only).
  struct Layout {
    int segments = 0;
    int points_per_segment = 0;
    /// Segments and points rounded up to kLaneMultiple; the padding weighs nothing.
    int padded_segments = 0;
    int padded_points = 0;
    /// Per segment: D's two columns, its length, half of it and its share of the total length.
    std::vector<double> map_1, map_2, length, half_length, frame_weight;
    /// Per point: its distance behind its segment's head end, its weight (length) in BL, and
    /// its segment's row of D.
    std::vector<double> offset, weight, point_map_1, point_map_2;
    /// The law's drag coefficients along and across the tangent.
    double along = 1.0, across = 1.0;
    bool centre_of_mass_frame = true;
    /// A material-point frame's segment and its distance behind that segment's head end.
    int frame_segment = 0;
    double frame_offset = 0.0;
    /// ∂φ/∂r of the frame's heading (constant: the headings are linear in r).
    double frame_rate[2] = {0.0, 0.0};
  };

 private:
  Layout layout_;
  VectorIsa isa_;
};

}  // namespace undulate::mechanics
