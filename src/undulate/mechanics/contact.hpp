#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "undulate/mechanics/body.hpp"
#include "undulate/mechanics/force_law.hpp"

namespace undulate::mechanics {

/// The smoothed contact switch c = ½(1 + tanh(u / width)) ∈ [0, 1] (science.md §2.3).
double smooth_contact(double u, double width);

/// A leg whose contact is a rule on the shape: down where u = row · r > 0 (girdle-phase and
/// half-plane rules; docs/mechanics.md "Limbs").
struct ShapeSwitch {
  Eigen::RowVectorXd row;
};

/// A leg whose contact follows the gait's phase τ = φ/2π: down from `touchdown` for `duty` of a
/// cycle (both fractions of a cycle), smoothed on the circle.
struct PhaseSchedule {
  double touchdown = 0.0;
  double duty = 0.5;
};

using ContactFunction = std::variant<ShapeSwitch, PhaseSchedule>;

/// A leg (science.md §2.3): a foot rigid with its girdle, `length` BL along `side` × the girdle's
/// left normal (side +1 left, −1 right).
struct Leg {
  /// "FL", "FR", "HL" or "HR".
  std::string name;
  /// Index into Limbs::girdles (a girdle carries a left and a right leg).
  int girdle = 0;
  double side = 1.0;
  double length = 0.17;
  ContactFunction contact;
};

enum class ContactRule { girdle_phase, half_plane, schedule };
const char* name(ContactRule rule);

/// The limbs of a model and the share of the weight they carry (science.md §2.3–2.4).
struct Limbs {
  /// The girdles' material points (fore, hind): what each evaluation asks the body for.
  std::vector<MaterialPoint> girdles;
  std::vector<Leg> legs;
  ContactRule rule = ContactRule::girdle_phase;
  /// Smoothing width of the contact switch, in u's units: the shape unit for shape rules, a
  /// fraction of a cycle for schedules.
  double contact_width = 0.5;
  /// γ, the share of the weight the stance feet carry; the trunk carries the rest.
  double weight_share = 0.0;
  ForceLaw foot_law = CoulombLaw{1.0, 1.0, 1.0};
  /// Width b of the belly's footprint for the tip-over test (BL).
  double belly_width = 0.1;

  bool empty() const { return legs.empty(); }
  /// True for schedules: contact then needs the gait's phase, not only the shape.
  bool depends_on_phase() const { return rule == ContactRule::schedule; }
};

/// The girdle-phase rule's switch for a leg at `girdle_s` on a serpenoid backbone
/// (b₁ = sin 2πξs, b₂ = cos 2πξs): the left foot is down where
/// u = cos(2πξs_g) w₁ − sin(2πξs_g) w₂ > 0, the right foot where u < 0 (science.md §2.3).
/// InputError unless the basis is such a pair.
ShapeSwitch girdle_phase_switch(const std::vector<CurvatureMode>& modes, double girdle_s,
                                double side);

/// The half-plane rule's switch (robot, science.md §2.3): FL and HR down where
/// sign·(r₁ − r₂) > 0, FR and HL where it is < 0.
ShapeSwitch half_plane_switch(const std::string& leg_name, double sign);

/// c_i for every leg at shape r and gait phase fraction `phase` (needed by schedules;
/// InputError without it).
void contact_values(const Limbs& limbs, const Eigen::VectorXd& r, std::optional<double> phase,
                    Eigen::VectorXd& values);

/// How the weight (total 1) is shared at one contact state: the feet carry
/// γ_eff = γ·min(1, Σc), split by c_i; the trunk carries 1 − γ_eff, uniformly along its length.
struct LoadShare {
  Eigen::VectorXd feet;
  double trunk = 1.0;
};
LoadShare load_share(const Limbs& limbs, const Eigen::VectorXd& contact);

/// Contact points that share one force law, at one shape, in the body frame. Point q carries
/// `weight[q]` (its length for per-length laws, its load for load-proportional ones).
/// A group of straight segments (non-empty `segment_length`) has each segment's centre as its
/// point: the solver integrates the law exactly along the segment, in a frame it interpolates
/// between the nodes' `law_tangent`s (docs/mechanics.md "Quadrature of the trunk").
/// One straight segment's maps, fixed by the shape (contact.cpp, segment_maps): the velocity the
/// law sees along it, (a₀, a₁, b₀, b₁) = from_twist ξ + from_centre (v_c, Ω) for a body twist ξ and
/// the centre's velocity and spin due to the shape change (segment_integral.hpp), and to_wrench
/// from the law's six moments to the segment's (F_x, F_y, τ).
struct SegmentMaps {
  // Left uninitialised (no zeroing when a group grows): segment_maps fills every member.
  SegmentMaps() {}  // NOLINT(modernize-use-equals-default)
  Eigen::Matrix<double, 4, 3> from_centre;
  Eigen::Matrix<double, 4, 3> from_twist;
  Eigen::Matrix<double, 3, 6> to_wrench;
};

struct ContactGroup {
  const ForceLaw* law = nullptr;
  Eigen::Matrix2Xd position;
  Eigen::Matrix2Xd tangent;
  Eigen::VectorXd weight;
  /// Rows 2q, 2q+1: ∂p_q/∂r.
  Eigen::MatrixXd position_jacobian;
  /// Row q: ∂θ_q/∂r of point q's tangent heading (a segment's, a foot's girdle's).
  Eigen::MatrixXd heading_jacobian;
  /// Segments only: each one's length (BL).
  Eigen::VectorXd segment_length;
  /// Segments only: the tangent the law sees at each segment's head node, centre and tail node
  /// (columns 3q, 3q + 1, 3q + 2). On a continuous backbone a node's tangent is the bisector of
  /// its two segments' (the end nodes extrapolate), so the frame is continuous along the body;
  /// on a link chain all three are the link's.
  Eigen::Matrix2Xd law_tangent;
  /// Segments only: whether a node's law_tangent bisects its two segments' tangents (the end
  /// nodes reflect the one neighbour's about their own) or is its segment's own.
  bool bisected_nodes = false;
  /// Segments only: each one's SegmentMaps.
  std::vector<SegmentMaps> segment_maps;

  int size() const { return static_cast<int>(weight.size()); }
  bool is_segments() const { return segment_length.size() > 0; }
};

/// Every contact group of a model at one shape: the solver's input.
struct ContactState {
  std::vector<ContactGroup> groups;

  double total_weight() const;
  /// True when every group's law is linear.
  bool is_linear() const;
};

/// One group: the body's points under `law`, each weighing its length (a limbless model).
ContactState single_group(const ForceLaw& law, const BodyState& body);

/// Fills `contacts` with the trunk group (weights from `share` and the law's kind; its segments
/// when `split_segments`, which needs `body.segments`, else its Gauss points) and, when there are
/// legs, the feet group (one point per leg at its foot). `body` must hold the frames of
/// `limbs.girdles`.
void assemble_contacts(const ForceLaw& trunk_law, const Limbs& limbs, const BodyState& body,
                       const LoadShare& share, bool split_segments, ContactState& contacts);

/// How a contact state built by assemble_contacts changes with the shape to second order, for an
/// exact ∂F/∂r (linearised_force_balance_shape_derivative): per group, ∂²p_q/∂r_i∂r_j of each
/// point (a segment's centre, a foot; rows 2q, 2q + 1, column i·m + j) and ∂w_q/∂r of its weight
/// (row q), the feet's and the trunk's shares moving with the contact values c_i.
struct ContactRates {
  std::vector<Eigen::MatrixXd> position_hessian;
  std::vector<Eigen::MatrixXd> weight_jacobian;
};

/// ContactRates of assemble_contacts(trunk_law, limbs, state, load_share(limbs, contact), true, ·)
/// at the shape `state` holds, evaluated by `body` with segment frames and the girdles' frames,
/// and the legs' contact values `contact` there (Body::position_hessians; the contact values'
/// ∂c_i/∂r = 2c_i(1 − c_i)/width · row_i). Where Σc = 1 exactly the shares have a kink
/// (γ min(1, Σc)); there the rate is the side Σc ≥ 1's. std::invalid_argument where a leg's
/// contact follows a schedule (it depends on the gait's phase), a leg's girdle or the contact
/// values do not match `limbs`, or the body's Hessians are not known.
void contact_rates(const ForceLaw& trunk_law, const Limbs& limbs, const Body& body,
                   const BodyState& state, const Eigen::VectorXd& contact, ContactRates& rates);

/// Tip-over (science.md §2.4): true when no loads ≥ 0 on the stance feet (c ≥ ½) summing to γ,
/// together with 1 − γ anywhere on the belly's footprint (the midline strip of width b), put the
/// centre of pressure on the centre of mass. Exact: the test is whether the centre of mass lies
/// in γ·hull(stance feet) ⊕ (1 − γ)·hull(footprint). Without stance feet the belly carries all.
bool tips_over(const Limbs& limbs, const BodyState& body, const Eigen::Matrix2Xd& feet,
               const Eigen::VectorXd& contact);

/// Whether two non-adjacent segments of the body cross (self-collision; a robot's links
/// overlapping). Segments k and k + 1 share a node and are never counted.
bool self_collides(const BodyState& body);
/// The same for a chain of segments given by its end points (head first) and each segment's
/// continuous heading; std::invalid_argument unless there is one more end point than heading.
bool self_collides(const Eigen::Matrix2Xd& nodes, const Eigen::VectorXd& heading);

}  // namespace undulate::mechanics
