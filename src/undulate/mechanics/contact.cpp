#include "undulate/mechanics/contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The Minkowski sum of two convex polygons, ccw as convex_hull gives them (a point or a segment
// too), by merging their edges in angular order from each one's lowest vertex: O(n + m), its
// vertices the sums p_i + q_j of the extreme pairs.
std::vector<Eigen::Vector2d> minkowski_sum(std::vector<Eigen::Vector2d> p,
                                           std::vector<Eigen::Vector2d> q) {
  auto from_lowest = [](std::vector<Eigen::Vector2d>& polygon) {
    const auto lowest =
        std::min_element(polygon.begin(), polygon.end(), [](const auto& a, const auto& b) {
          return a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
        });
    std::rotate(polygon.begin(), lowest, polygon.end());
    polygon.push_back(polygon[0]);
    polygon.push_back(polygon[1 % (polygon.size() - 1)]);
  };
  from_lowest(p);
  from_lowest(q);
  std::vector<Eigen::Vector2d> sum;
  sum.reserve(p.size() + q.size());
  std::size_t i = 0, j = 0;
  while (i + 2 < p.size() || j + 2 < q.size()) {
    sum.push_back(p[i] + q[j]);
    const Eigen::Vector2d a = p[i + 1] - p[i], b = q[j + 1] - q[j];
    const double turn = a.x() * b.y() - a.y() * b.x();
    // The edge that turns less goes first (both when parallel); once one polygon's edges are all
    // taken, the other's follow whatever rounding says of the turn, and every pass advances (a
    // NaN turn takes q's edge).
    const bool more_p = i + 2 < p.size(), more_q = j + 2 < q.size();
    const bool take_p = more_p && (turn >= 0.0 || !more_q);
    const bool take_q = more_q && (!(turn > 0.0) || !more_p);
    if (take_p) ++i;
    if (take_q) ++j;
  }
  return sum;
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// Whether p lies in the convex polygon `hull` (ccw), within `tolerance`.
bool inside(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p, double tolerance) {
  if (hull.empty()) return false;
  if (hull.size() == 1) return (hull[0] - p).norm() <= tolerance;
  if (hull.size() == 2) return distance_to_segment(p, hull[0], hull[1]) <= tolerance;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < -tolerance * (b - a).norm()) return false;
  }
  return true;
}

// The law integrated exactly along the trunk's straight segments. On segment q (length L,
// centre p_c, tangent t, normal n) the point u behind the centre (u ∈ [−L/2, L/2]) sits at
// p_c − u t and moves at v(u) = v_c − u Ω n, the chain's velocity, continuous from segment to
// segment. The frame the law sees is interpolated linearly from the head node's to the tail
// node's (the bisector of the two segments' tangents on a backbone; the link's own on a chain),
// t̃ = t_m + u dt, ñ = n_m + u dn, and so are the velocity's components in it,
// α(u) = a₀ + a₁u and z(u) = b₀ + b₁u: both are continuous along the body, and the law
// integrates in closed form (segment_integral.hpp). The force is ∫ (f_t t̃ + f_n ñ) du and its
// torque ∫ (p_c − u t) × (f_t t̃ + f_n ñ) du, both linear in the law's six moments; the Jacobian
// chains the law's derivatives in (a₀, a₁, b₀, b₁) with theirs in ξ. All of it but the law and
// the shape velocity's part is fixed by the shape: segment_maps computes it once per state.
SegmentMaps segment_maps(const ContactGroup& group, int q) {
  auto left_normal = [](const Eigen::Vector2d& t) { return Eigen::Vector2d(-t.y(), t.x()); };
  const Eigen::Vector2d p = group.position.col(q);
  const Eigen::Vector2d t = group.tangent.col(q);
  const Eigen::Vector2d n = left_normal(t);
  const double length = group.segment_length(q);
  const double half = 0.5 * length;
  // Head node at u = −L/2, tail node at u = L/2.
  const Eigen::Vector2d head_t = group.law_tangent.col(3 * q);
  const Eigen::Vector2d tail_t = group.law_tangent.col(3 * q + 2);
  const Eigen::Vector2d head_n = left_normal(head_t);
  const Eigen::Vector2d tail_n = left_normal(tail_t);
  // (a₀, a₁, b₀, b₁) from the centre's velocity and the spin (v_c, Ω): the nodes move at
  // v_c ± (L/2) Ω n.
  SegmentMaps maps;
  Eigen::Matrix<double, 4, 3>& from_centre = maps.from_centre;
  const auto node_row = [&](const Eigen::Vector2d& axis, double side) {
    return Eigen::RowVector3d(axis.x(), axis.y(), side * half * axis.dot(n));
  };
  const Eigen::RowVector3d head_alpha = node_row(head_t, 1.0), tail_alpha = node_row(tail_t, -1.0);
  const Eigen::RowVector3d head_z = node_row(head_n, 1.0), tail_z = node_row(tail_n, -1.0);
  from_centre << 0.5 * (head_alpha + tail_alpha), (tail_alpha - head_alpha) / length,
      0.5 * (head_z + tail_z), (tail_z - head_z) / length;
  // (v_c, Ω) = [G(p_c); e_θᵀ] ξ + (the shape velocity's linear, angular).
  Eigen::Matrix3d centre_from_twist;
  centre_from_twist << 1.0, 0.0, -p.y(), 0.0, 1.0, p.x(), 0.0, 0.0, 1.0;
  maps.from_twist = from_centre * centre_from_twist;
  // (F_x, F_y, τ) = density · mix · (∫f_t, ∫u f_t, ∫u² f_t, ∫f_n, ∫u f_n, ∫u² f_n).
  const Eigen::Vector2d t_m = 0.5 * (head_t + tail_t), dt = (tail_t - head_t) / length;
  const Eigen::Vector2d n_m = 0.5 * (head_n + tail_n), dn = (tail_n - head_n) / length;
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 6> force_mix, moment_mix;
  force_mix << t_m, dt, zero, n_m, dn, zero;
  moment_mix << zero, t_m, dt, zero, n_m, dn;
  const double density = group.weight(q) / length;
  maps.to_wrench.topRows<2>() = density * force_mix;
  maps.to_wrench.row(2) = density * (p.x() * force_mix.row(1) - p.y() * force_mix.row(0) -
                                     (t.x() * moment_mix.row(1) - t.y() * moment_mix.row(0)));
  return maps;
}

}  // namespace

double smooth_contact(double u, double width) {
  return 0.5 * (1.0 + std::tanh(u / width));
}

const char* name(ContactRule rule) {
  switch (rule) {
    case ContactRule::girdle_phase:
      return "girdle-phase";
    case ContactRule::half_plane:
      return "half-plane";
    case ContactRule::schedule:
      return "schedule";
  }
  return "unknown";
}

ShapeSwitch girdle_phase_switch(const std::vector<CurvatureMode>& modes, double girdle_s,
                                double side) {
  if (modes.size() != 2 || modes[0].kind != CurvatureMode::Kind::sine ||
      modes[1].kind != CurvatureMode::Kind::cosine || modes[0].parameter != modes[1].parameter) {
    throw InputError(
        "the girdle-phase contact rule needs a serpenoid backbone (b1 = sin 2 pi xi s, b2 = cos 2 "
        "pi xi s)");
  }
  const double a = kTwoPi * modes[0].parameter * girdle_s;
  ShapeSwitch out;
  out.row = Eigen::RowVector2d(side * std::cos(a), -side * std::sin(a));
  return out;
}

ShapeSwitch half_plane_switch(const std::string& leg_name, double sign) {
  const bool counter_diagonal = leg_name == "FL" || leg_name == "HR";
  const double s = counter_diagonal ? sign : -sign;
  ShapeSwitch out;
  out.row = Eigen::RowVector2d(s, -s);
  return out;
}

void contact_values(const Limbs& limbs, const Eigen::VectorXd& r, std::optional<double> phase,
                    Eigen::VectorXd& values) {
  values.resize(static_cast<Eigen::Index>(limbs.legs.size()));
  for (std::size_t i = 0; i < limbs.legs.size(); ++i) {
    const Leg& leg = limbs.legs[i];
    const auto index = static_cast<Eigen::Index>(i);
    if (const auto* shape = std::get_if<ShapeSwitch>(&leg.contact)) {
      values(index) = smooth_contact(shape->row.dot(r), limbs.contact_width);
      continue;
    }
    if (!phase) {
      throw InputError(
          "the contact schedule depends on the gait's phase, not on the shape: fields, the "
          "linear connection and the Stokes estimate need a shape rule (girdle-phase or "
          "half-plane)");
    }
    const auto& schedule = std::get<PhaseSchedule>(leg.contact);
    // u > 0 on the stance arc, scaled so that u is the distance to the nearest switch, in cycles.
    const double half = 0.5 * schedule.duty;
    const double u =
        (std::cos(kTwoPi * (*phase - schedule.touchdown - half)) - std::cos(kTwoPi * half)) /
        (kTwoPi * std::sin(kTwoPi * half));
    values(index) = smooth_contact(u, limbs.contact_width);
  }
}

LoadShare load_share(const Limbs& limbs, const Eigen::VectorXd& contact) {
  LoadShare share;
  share.feet = Eigen::VectorXd::Zero(contact.size());
  const double total = contact.sum();
  if (total <= 0.0) return share;
  const double feet = limbs.weight_share * std::min(1.0, total);
  share.feet = contact * (feet / total);
  share.trunk = 1.0 - feet;
  return share;
}

void contact_rates(const ForceLaw& trunk_law, const Limbs& limbs, const Body& body,
                   const BodyState& state, const Eigen::VectorXd& contact, ContactRates& rates) {
  const auto legs = static_cast<Eigen::Index>(limbs.legs.size());
  const Eigen::Index m = body.shape_dim();
  if (contact.size() != legs) {
    throw std::invalid_argument("contact_rates: one contact value per leg is needed");
  }
  Eigen::MatrixXd girdles;
  rates.position_hessian.resize(limbs.empty() ? 1 : 2);
  rates.weight_jacobian.resize(limbs.empty() ? 1 : 2);
  body.position_hessians(state, limbs.girdles, rates.position_hessian[0], girdles);
  // ∂c_i/∂r, then the shares' (load_share): γ_eff = γ min(1, Σc) split by c_i.
  Eigen::MatrixXd contact_rate(legs, m);
  for (Eigen::Index i = 0; i < legs; ++i) {
    const Leg& leg = limbs.legs[static_cast<std::size_t>(i)];
    if (leg.girdle < 0 || static_cast<std::size_t>(leg.girdle) >= limbs.girdles.size()) {
      throw std::invalid_argument("contact_rates: leg " + leg.name + " has no girdle " +
                                  std::to_string(leg.girdle));
    }
    const auto* shape = std::get_if<ShapeSwitch>(&leg.contact);
    if (shape == nullptr) {
      throw std::invalid_argument(
          "contact_rates: a leg's contact follows a schedule, which depends on the gait's phase, "
          "not on the shape");
    }
    contact_rate.row(i) = 2.0 * contact(i) * (1.0 - contact(i)) / limbs.contact_width * shape->row;
  }
  Eigen::MatrixXd feet_rate = Eigen::MatrixXd::Zero(legs, m);
  Eigen::RowVectorXd trunk_rate = Eigen::RowVectorXd::Zero(m);
  const double total = contact.sum();
  if (legs > 0 && total > 0.0) {
    const Eigen::RowVectorXd total_rate = contact_rate.colwise().sum();
    if (total < 1.0) {
      feet_rate = limbs.weight_share * contact_rate;
      trunk_rate = -limbs.weight_share * total_rate;
    } else {
      feet_rate = limbs.weight_share / total * (contact_rate - contact * total_rate / total);
    }
  }
  const int n = body.segment_count();
  Eigen::MatrixXd& trunk_weight = rates.weight_jacobian[0];
  trunk_weight = Eigen::MatrixXd::Zero(n, m);
  if (is_load_proportional(trunk_law)) {
    trunk_weight = body.segment_lengths() * trunk_rate;
  }
  if (limbs.empty()) return;
  // A foot at p_g + reach n(θ_g): ∂²/∂r_i∂r_j adds −reach n ∂_iθ_g ∂_jθ_g.
  Eigen::MatrixXd& feet = rates.position_hessian[1];
  feet.resize(2 * legs, m * m);
  for (Eigen::Index i = 0; i < legs; ++i) {
    const Leg& leg = limbs.legs[static_cast<std::size_t>(i)];
    const MaterialFrame& girdle = state.material[static_cast<std::size_t>(leg.girdle)];
    const Eigen::Vector2d normal(-std::sin(girdle.heading), std::cos(girdle.heading));
    for (Eigen::Index c = 0; c < m * m; ++c) {
      feet.block<2, 1>(2 * i, c) = girdles.block<2, 1>(2 * leg.girdle, c) -
                                   leg.side * leg.length * normal * girdle.heading_jacobian(c / m) *
                                       girdle.heading_jacobian(c % m);
    }
  }
  rates.weight_jacobian[1] = feet_rate;
}

double ContactState::total_weight() const {
  double total = 0.0;
  for (const auto& group : groups) total += group.weight.sum();
  return total;
}

bool ContactState::is_linear() const {
  return std::all_of(groups.begin(), groups.end(),
                     [](const ContactGroup& group) { return mechanics::is_linear(*group.law); });
}

ContactState single_group(const ForceLaw& law, const BodyState& body) {
  ContactState contacts;
  assemble_contacts(law, Limbs{}, body, LoadShare{}, !body.segments.empty(), contacts);
  return contacts;
}

void assemble_contacts(const ForceLaw& trunk_law, const Limbs& limbs, const BodyState& body,
                       const LoadShare& share, bool split_segments, ContactState& contacts) {
  const std::size_t count = limbs.empty() ? 1 : 2;
  contacts.groups.resize(count);
  ContactGroup& trunk = contacts.groups[0];
  trunk.law = &trunk_law;
  const double load = is_load_proportional(trunk_law) ? share.trunk : 1.0;
  if (split_segments) {
    UNDULATE_ASSERT(!body.segments.empty(), "split segments need the segments' frames");
    const auto n = static_cast<int>(body.segments.size());
    const auto m = body.position_jacobian.cols();
    const int per_segment = body.size() / n;
    trunk.position.resize(2, n);
    trunk.tangent.resize(2, n);
    trunk.segment_length.resize(n);
    trunk.position_jacobian.resize(2 * n, m);
    trunk.heading_jacobian.resize(n, m);
    for (int k = 0; k < n; ++k) {
      const MaterialFrame& frame = body.segments[static_cast<std::size_t>(k)];
      trunk.position.col(k) = frame.position;
      trunk.tangent.col(k) = Eigen::Vector2d(std::cos(frame.heading), std::sin(frame.heading));
      trunk.segment_length(k) = body.length.segment(k * per_segment, per_segment).sum();
      trunk.position_jacobian.middleRows(2 * k, 2) = frame.position_jacobian;
      trunk.heading_jacobian.row(k) = frame.heading_jacobian;
    }
    trunk.weight = trunk.segment_length * load;
    trunk.law_tangent.resize(2, 3 * n);
    trunk.bisected_nodes = body.smooth && n > 1;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d t = trunk.tangent.col(k);
      // The node's tangent toward `neighbour`; an end node reflects the one neighbour about t.
      auto node = [&](int neighbour, bool end) {
        if (!trunk.bisected_nodes) return t;
        Eigen::Vector2d other = trunk.tangent.col(neighbour);
        if (end) other = 2.0 * t.dot(other) * t - other;
        return Eigen::Vector2d((t + other).normalized());
      };
      trunk.law_tangent.col(3 * k) = k == 0 ? node(1, true) : node(k - 1, false);
      trunk.law_tangent.col(3 * k + 1) = t;
      trunk.law_tangent.col(3 * k + 2) = k + 1 == n ? node(k - 1, true) : node(k + 1, false);
    }
    trunk.segment_maps.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      trunk.segment_maps[static_cast<std::size_t>(k)] = segment_maps(trunk, k);
    }
  } else {
    UNDULATE_ASSERT(body.position_jacobian.rows() == 2 * body.size(),
                    "points need the points' Jacobians (a body evaluated without segment frames)");
    trunk.position = body.position;
    trunk.tangent = body.tangent;
    trunk.weight = body.length * load;
    trunk.position_jacobian = body.position_jacobian;
    trunk.heading_jacobian = body.heading_jacobian;
    trunk.segment_length.resize(0);
    trunk.segment_maps.clear();
    trunk.bisected_nodes = false;
  }
  if (count == 1) return;

  UNDULATE_ASSERT(body.material.size() == limbs.girdles.size(), "one frame per girdle");
  ContactGroup& feet = contacts.groups[1];
  const auto legs = static_cast<int>(limbs.legs.size());
  const auto m = body.position_jacobian.cols();
  feet.law = &limbs.foot_law;
  feet.position.resize(2, legs);
  feet.tangent.resize(2, legs);
  feet.position_jacobian.resize(2 * legs, m);
  feet.heading_jacobian.resize(legs, m);
  feet.weight = share.feet;
  for (int i = 0; i < legs; ++i) {
    const Leg& leg = limbs.legs[static_cast<std::size_t>(i)];
    const MaterialFrame& girdle = body.material[static_cast<std::size_t>(leg.girdle)];
    const Eigen::Vector2d t(std::cos(girdle.heading), std::sin(girdle.heading));
    const Eigen::Vector2d n(-t.y(), t.x());
    const double reach = leg.side * leg.length;
    feet.position.col(i) = girdle.position + reach * n;
    feet.tangent.col(i) = t;
    // ∂n/∂θ = −t: bending the girdle sweeps the foot.
    feet.position_jacobian.middleRows(2 * i, 2) =
        girdle.position_jacobian - reach * t * girdle.heading_jacobian;
    feet.heading_jacobian.row(i) = girdle.heading_jacobian;
  }
}

namespace {

// Segments [first, last) of the chain.
struct ChainPiece {
  Eigen::Index first, last;
};

class CollisionSearch {
 public:
  CollisionSearch(const Eigen::Matrix2Xd& nodes, const Eigen::VectorXd& heading)
      : nodes_(nodes), heading_(heading) {}

  // Whether two non-adjacent segments of the chain cross. A chain whose headings stay within π
  // is settled before any arc length is needed.
  bool anywhere() {
    const ChainPiece chain{0, nodes_.cols() - 1};
    if (chain.last <= 2 || monotone(chain)) return false;
    thread_local std::vector<double> arc;  // reused: a field evaluates one shape after another
    arc.resize(static_cast<std::size_t>(nodes_.cols()));
    arc[0] = 0.0;
    for (Eigen::Index k = 1; k < nodes_.cols(); ++k) {
      arc[k] = arc[k - 1] + (nodes_.col(k) - nodes_.col(k - 1)).norm();
    }
    arc_ = arc.data();
    return within(chain);
  }

 private:
  // Whether two non-adjacent segments within `piece` cross.
  bool within(const ChainPiece& piece) const {
    if (piece.last - piece.first <= 2 || monotone(piece)) return false;
    const Eigen::Index middle = (piece.first + piece.last) / 2;
    const ChainPiece head{piece.first, middle}, tail{middle, piece.last};
    return within(head) || within(tail) || between(head, tail);
  }

  // Whether a segment of `a` crosses a non-adjacent one of `b`, which follows it along the chain.
  bool between(const ChainPiece& a, const ChainPiece& b) const {
    if (monotone({a.first, b.last})) return false;
    Eigen::Vector2d centre_a, centre_b;
    const double reach = bound(a, centre_a) + bound(b, centre_b);
    // Disjoint circles (with a margin for rounding) hold no crossing.
    if ((centre_a - centre_b).squaredNorm() > reach * reach * (1.0 + 1e-9)) return false;
    const Eigen::Index size_a = a.last - a.first, size_b = b.last - b.first;
    if (size_a == 1 && size_b == 1) return b.first > a.first + 1 && crosses(a.first, b.first);
    if (size_a >= size_b) {
      const Eigen::Index middle = (a.first + a.last) / 2;
      return between({a.first, middle}, b) || between({middle, a.last}, b);
    }
    const Eigen::Index middle = (b.first + b.last) / 2;
    return between(a, {b.first, middle}) || between(a, {middle, b.last});
  }

  // Headings within less than π of each other: every tangent has a positive component along
  // their mean direction, along which the piece then advances strictly, so it cannot cross itself.
  bool monotone(const ChainPiece& piece) const {
    const auto headings = heading_.segment(piece.first, piece.last - piece.first);
    return headings.maxCoeff() - headings.minCoeff() < std::numbers::pi * (1.0 - 1e-9);
  }

  // A circle holding the piece: its centre the middle node (the middle segment's midpoint for an
  // odd count), its radius the arc from there to the farther end (the chain moves no farther
  // than its arc length).
  double bound(const ChainPiece& piece, Eigen::Vector2d& centre) const {
    const Eigen::Index low = (piece.first + piece.last) / 2;
    const Eigen::Index high = (piece.first + piece.last + 1) / 2;
    centre = 0.5 * (nodes_.col(low) + nodes_.col(high));
    return std::max(arc_[low] - arc_[piece.first], arc_[piece.last] - arc_[high]) +
           0.5 * (arc_[high] - arc_[low]);
  }

  bool crosses(Eigen::Index i, Eigen::Index j) const {
    const Eigen::Vector2d a = nodes_.col(i), b = nodes_.col(i + 1);
    const Eigen::Vector2d c = nodes_.col(j), d = nodes_.col(j + 1);
    const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
    return ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0));
  }

  const Eigen::Matrix2Xd& nodes_;
  const Eigen::VectorXd& heading_;
  const double* arc_ = nullptr;  // arc length from the head to each node
};

}  // namespace

bool self_collides(const BodyState& body) {
  UNDULATE_ASSERT(body.heading.size() + 1 == body.nodes.cols(), "one heading per segment");
  // A hierarchy along the chain: pieces that turn by less than π, or lie far apart in the plane,
  // are never split further (against n² pairs of segments).
  return CollisionSearch(body.nodes, body.heading).anywhere();
}

bool self_collides(const Eigen::Matrix2Xd& nodes, const Eigen::VectorXd& heading) {
  if (heading.size() + 1 != nodes.cols()) {
    throw std::invalid_argument("self_collides: " + std::to_string(nodes.cols()) +
                                " end points for " + std::to_string(heading.size()) +
                                " segment headings (expected one more)");
  }
  return CollisionSearch(nodes, heading).anywhere();
}

bool tips_over(const Limbs& limbs, const BodyState& body, const Eigen::Matrix2Xd& feet,
               const Eigen::VectorXd& contact) {
  std::vector<Eigen::Vector2d> stance;
  for (Eigen::Index i = 0; i < contact.size(); ++i) {
    if (contact(i) >= 0.5) stance.emplace_back(feet.col(i));
  }

  // The footprint: each segment's rectangle of width b about the midline; the centre of mass of
  // the uniform midline.
  const int segments = static_cast<int>(body.nodes.cols()) - 1;
  const int per_segment = body.size() / segments;
  const double half_width = 0.5 * limbs.belly_width;
  std::vector<Eigen::Vector2d> footprint;
  footprint.reserve(static_cast<std::size_t>(4 * segments));
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double length = 0.0;
  for (int k = 0; k < segments; ++k) {
    const Eigen::Vector2d t = body.tangent.col(k * per_segment);
    const Eigen::Vector2d n(-t.y(), t.x());
    const double l = (body.nodes.col(k + 1) - body.nodes.col(k)).norm();
    centre += 0.5 * l * (body.nodes.col(k) + body.nodes.col(k + 1));
    length += l;
    for (int end = 0; end < 2; ++end) {
      footprint.emplace_back(body.nodes.col(k + end) + half_width * n);
      footprint.emplace_back(body.nodes.col(k + end) - half_width * n);
    }
  }
  centre /= length;

  std::vector<Eigen::Vector2d> belly = convex_hull(std::move(footprint));
  if (stance.empty()) return !inside(belly, centre, 1e-12);
  const double gamma = limbs.weight_share;
  std::vector<Eigen::Vector2d> feet_hull = convex_hull(std::move(stance));
  for (auto& foot : feet_hull) foot *= gamma;
  for (auto& b : belly) b *= 1.0 - gamma;
  return !inside(minkowski_sum(std::move(feet_hull), std::move(belly)), centre, 1e-12);
}

}  // namespace undulate::mechanics
