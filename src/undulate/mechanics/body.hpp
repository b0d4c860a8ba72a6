#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace undulate::mechanics {

/// "(r₁, r₂, …)" with six significant digits, for messages that name a shape.
std::string format_shape(const Eigen::VectorXd& r);

/// One curvature basis function b(s), s ∈ [0, 1] (science.md §2.1), with a closed-form integral.
struct CurvatureMode {
  enum class Kind { sine, cosine, power };
  Kind kind = Kind::sine;
  /// sine/cosine: spatial frequency ξ in waves per BL (b = sin 2πξs or cos 2πξs);
  /// power: the exponent p (b = s^p, p ≥ 0).
  double parameter = 1.0;

  double value(double s) const;
  /// ∫₀ˢ b(u) du.
  double integral(double s) const;
};

/// The paper's serpenoid basis: b₁ = sin 2πξs, b₂ = cos 2πξs (paper eq. 1).
std::vector<CurvatureMode> serpenoid_modes(double spatial_frequency);

/// A shape-dependent change of body frame: the pose h(r) = (x, y, θ) ∈ SE(2) of the frame used
/// relative to the frame `BodyFrame::kind` defines (the minimum-perturbation frame is one).
class FrameOffset {
 public:
  virtual ~FrameOffset() = default;
  /// h(r) and its shape Jacobian ∂h/∂r (3 × m).
  virtual void evaluate(const Eigen::VectorXd& r, Eigen::Vector3d& offset,
                        Eigen::Matrix3Xd& jacobian) const = 0;
};

/// Where the body frame sits (science.md §2.1–2.2).
struct BodyFrame {
  enum class Kind {
    /// Origin at the centre of mass (uniform line density), x along the mean heading.
    com_mean,
    /// Origin at the material point at arc length `s`, x along its heading. A link's centre is
    /// the material point at that link's midpoint.
    material_point,
  };
  Kind kind = Kind::com_mean;
  double s = 0.5;
  /// When set, the frame is `kind`'s frame moved by offset->evaluate(r): g_used = g_kind · h(r).
  std::shared_ptr<const FrameOffset> offset;
};

/// A material point of the body (a girdle): on segment `segment`, `offset` BL behind that segment's
/// head end, with heading θ = heading_row · r (exact for a curvature backbone, the link's heading
/// on a chain).
struct MaterialPoint {
  int segment = 0;
  double offset = 0.0;
  Eigen::RowVectorXd heading_row;
};

/// A material point's position and heading in the body frame at one shape, with their shape
/// Jacobians (∂p/∂r, 2 × m; ∂θ/∂r, 1 × m).
struct MaterialFrame {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
  Eigen::Matrix2Xd position_jacobian;
  Eigen::RowVectorXd heading_jacobian;
};

/// Contact points of a body at one shape, all in the body frame. Point q stands for `length[q]`
/// BL of body; velocities are v_q = (ξx − ξθ p_y, ξy + ξθ p_x) + (∂p_q/∂r) ṙ.
struct BodyState {
  Eigen::Matrix2Xd position;
  /// Unit tangent toward the head.
  Eigen::Matrix2Xd tangent;
  Eigen::VectorXd length;
  /// Rows 2q, 2q+1: ∂p_q/∂r (2 × m per point); no rows (still m columns) when the segments'
  /// frames are asked for, whose own Jacobians the split-segment integration uses instead.
  Eigen::MatrixXd position_jacobian;
  /// Row q: ∂θ_q/∂r of point q's tangent heading; no rows when the segments' frames are asked for.
  Eigen::MatrixXd heading_jacobian;
  /// The segments' end points, head first (segment count + 1 columns).
  Eigen::Matrix2Xd nodes;
  /// Each segment's heading in the body frame (rad), continuous along the body (not wrapped).
  Eigen::VectorXd heading;
  /// The requested material points, in the order asked for.
  std::vector<MaterialFrame> material;
  /// Each segment's centre and heading, when asked for (split-segment contact integration).
  std::vector<MaterialFrame> segments;
  /// True for a continuous backbone (its segments sample a smooth curve), false for links.
  bool smooth = false;

  int size() const { return static_cast<int>(length.size()); }
};

/// A planar body as a chain of straight segments, numbered from the head, whose headings are linear
/// in the shape r: θ_k(r) = (D r)_k. A continuous curvature backbone is N equal segments with
/// D_kj = ∫₀^{s_k} b_j at segment midpoints; a link chain has θ_k = Σ_{j<k} α_j with α = B r.
/// Each segment carries Gauss–Legendre points for the force integrals (2 points integrate the
/// viscous drag of a rigid link exactly). Immutable; evaluate() is thread-safe.
class Body {
 public:
  /// Continuous backbone of total length 1 BL with κ(s) = Σ r_j b_j(s) (science.md §2.1).
  static Body curvature_backbone(std::vector<CurvatureMode> modes, int elements, BodyFrame frame,
                                 int points_per_element = 1);
  /// n rigid links, head first, lengths normalised to sum 1 BL; joint angles α = B r with B of size
  /// (n − 1) × m (science.md §2.2).
  static Body link_chain(const std::vector<double>& lengths, const Eigen::MatrixXd& joint_basis,
                         BodyFrame frame, int points_per_link);

  int shape_dim() const { return static_cast<int>(heading_map_.cols()); }
  int segment_count() const { return static_cast<int>(segment_length_.size()); }
  int point_count() const { return segment_count() * static_cast<int>(node_.size()); }
  const Eigen::VectorXd& segment_lengths() const { return segment_length_; }
  /// D (segments × m): segment k's heading is θ_k = (D r)_k.
  const Eigen::MatrixXd& heading_map() const { return heading_map_; }
  /// Each segment's Gauss–Legendre points as fractions of its length behind its head end, and
  /// their weights (summing to 1): point q of segment k stands for weight_q L_k of body.
  const std::vector<double>& point_offsets() const { return node_; }
  const std::vector<double>& point_weights() const { return weight_; }
  const BodyFrame& frame() const { return frame_; }
  /// The same body in another frame.
  Body with_frame(BodyFrame frame) const;

  /// The curvature basis of a backbone (empty for a link chain).
  const std::vector<CurvatureMode>& modes() const { return modes_; }

  /// The material point at arc length s ∈ [0, 1] BL from the head; on a chain, `link` (0-based)
  /// picks the link when s lies on a joint (−1: the link containing s, the head link at a joint).
  MaterialPoint material_point(double s, int link = -1) const;

  /// Fills `state` with the contact points at shape r, the frames of `material_points` and, with
  /// `segment_frames`, every segment's centre frame (allocates only on the first call).
  void evaluate(const Eigen::VectorXd& r, BodyState& state,
                const std::vector<MaterialPoint>& material_points = {},
                bool segment_frames = false) const;

  /// Whether position_hessians is known: the frame has no offset (an offset's second derivatives
  /// in r are not).
  bool has_position_hessians() const { return !frame_.offset; }
  /// ∂²p/∂r_i∂r_j in the body frame at the shape `state` holds (evaluated with segment frames and
  /// the frames of `material_points`) of each segment's centre (`segments`, rows 2k, 2k + 1) and of
  /// each material point (`material`, rows 2i, 2i + 1), column i·m + j. Exact, as the headings are
  /// linear in r (docs/mechanics.md "Connection, height function, linearity").
  /// std::invalid_argument if `state` lacks those frames or has_position_hessians() is false.
  void position_hessians(const BodyState& state, const std::vector<MaterialPoint>& material_points,
                         Eigen::MatrixXd& segments, Eigen::MatrixXd& material) const;

 private:
  Body(Eigen::MatrixXd heading_map, Eigen::VectorXd segment_length, BodyFrame frame,
       int points_per_segment, std::vector<CurvatureMode> modes);

  std::vector<CurvatureMode> modes_;
  Eigen::MatrixXd heading_map_;
  Eigen::VectorXd segment_length_;
  BodyFrame frame_;
  std::vector<double> node_;
  std::vector<double> weight_;
};

/// Gauss–Legendre nodes and weights on [0, 1] (weights sum to 1).
void gauss_legendre(int points, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace undulate::mechanics
