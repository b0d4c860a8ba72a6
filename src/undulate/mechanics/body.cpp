#include "undulate/mechanics/body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

double CurvatureMode::value(double s) const {
  switch (kind) {
    case Kind::sine:
      return std::sin(kTwoPi * parameter * s);
    case Kind::cosine:
      return std::cos(kTwoPi * parameter * s);
    case Kind::power:
      return std::pow(s, parameter);
  }
  return 0.0;
}

double CurvatureMode::integral(double s) const {
  const double w = kTwoPi * parameter;
  switch (kind) {
    case Kind::sine:
      return w == 0.0 ? 0.0 : (1.0 - std::cos(w * s)) / w;
    case Kind::cosine:
      return w == 0.0 ? s : std::sin(w * s) / w;
    case Kind::power:
      return std::pow(s, parameter + 1.0) / (parameter + 1.0);
  }
  return 0.0;
}

std::vector<CurvatureMode> serpenoid_modes(double spatial_frequency) {
  return {{CurvatureMode::Kind::sine, spatial_frequency},
          {CurvatureMode::Kind::cosine, spatial_frequency}};
}

void gauss_legendre(int points, std::vector<double>& nodes, std::vector<double>& weights) {
  UNDULATE_ASSERT(points >= 1, "Gauss-Legendre needs at least one point");
  const auto n = static_cast<std::size_t>(points);
  nodes.assign(n, 0.5);
  weights.assign(n, 1.0);
  if (points == 1) return;
  for (std::size_t i = 0; i < n; ++i) {
    // Newton on the Legendre polynomial P_n; P_n' = n (x P_n − P_{n−1}) / (x² − 1).
    double x = std::cos(std::numbers::pi * (static_cast<double>(i) + 0.75) / (points + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double previous = 1.0;
      double current = x;
      for (int k = 2; k <= points; ++k) {
        const double next = ((2.0 * k - 1.0) * x * current - (k - 1.0) * previous) / k;
        previous = current;
        current = next;
      }
      derivative = points * (x * current - previous) / (x * x - 1.0);
      const double step = current / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    nodes[i] = 0.5 * (1.0 - x);
    weights[i] = 1.0 / ((1.0 - x * x) * derivative * derivative);
  }
}

Body::Body(Eigen::MatrixXd heading_map, Eigen::VectorXd segment_length, BodyFrame frame,
           int points_per_segment, std::vector<CurvatureMode> modes)
    : modes_(std::move(modes)),
      heading_map_(std::move(heading_map)),
      segment_length_(std::move(segment_length)),
      frame_(frame) {
  gauss_legendre(points_per_segment, node_, weight_);
}

Body Body::with_frame(BodyFrame frame) const {
  Body body = *this;
  body.frame_ = std::move(frame);
  return body;
}

Body Body::curvature_backbone(std::vector<CurvatureMode> modes, int elements, BodyFrame frame,
                              int points_per_element) {
  if (elements < 2 || modes.empty()) {
    throw std::invalid_argument("a curvature backbone needs at least 2 elements and 1 mode, got " +
                                std::to_string(elements) + " elements and " +
                                std::to_string(modes.size()) + " modes");
  }
  const int m = static_cast<int>(modes.size());
  Eigen::MatrixXd map(elements, m);
  for (int k = 0; k < elements; ++k) {
    const double s = (k + 0.5) / elements;
    for (int j = 0; j < m; ++j) map(k, j) = modes[static_cast<std::size_t>(j)].integral(s);
  }
  return Body(std::move(map), Eigen::VectorXd::Constant(elements, 1.0 / elements), frame,
              points_per_element, std::move(modes));
}

Body Body::link_chain(const std::vector<double>& lengths, const Eigen::MatrixXd& joint_basis,
                      BodyFrame frame, int points_per_link) {
  const int n = static_cast<int>(lengths.size());
  if (n < 2 || joint_basis.rows() != n - 1) {
    throw std::invalid_argument(
        "a link chain needs at least 2 links and a joint basis with one row "
        "per joint: got " +
        std::to_string(n) + " links and " + std::to_string(joint_basis.rows()) + " rows");
  }
  Eigen::VectorXd length(n);
  double total = 0.0;
  for (double l : lengths) total += l;
  for (int k = 0; k < n; ++k) length(k) = lengths[static_cast<std::size_t>(k)] / total;
  Eigen::MatrixXd map = Eigen::MatrixXd::Zero(n, joint_basis.cols());
  for (int k = 1; k < n; ++k) map.row(k) = map.row(k - 1) + joint_basis.row(k - 1);
  return Body(std::move(map), std::move(length), frame, points_per_link, {});
}

MaterialPoint Body::material_point(double s, int link) const {
  if (!(s >= 0.0 && s <= 1.0) || link >= segment_count()) {
    throw std::invalid_argument("material point off the body: s = " + std::to_string(s) +
                                " (expected [0, 1]), link " + std::to_string(link) + " of " +
                                std::to_string(segment_count()));
  }
  MaterialPoint point;
  double start = 0.0;
  int k = 0;
  if (link >= 0) {
    for (; k < link; ++k) start += segment_length_(k);
  } else {
    while (k < segment_count() - 1 && s > start + segment_length_(k)) start += segment_length_(k++);
  }
  point.segment = k;
  point.offset = std::clamp(s - start, 0.0, segment_length_(k));
  point.heading_row = heading_map_.row(k);
  if (!modes_.empty()) {
    for (std::size_t j = 0; j < modes_.size(); ++j) {
      point.heading_row(static_cast<Eigen::Index>(j)) = modes_[j].integral(s);
    }
  }
  return point;
}

namespace {

// The frame of the point `offset` behind a segment's head end, in the chain's raw frame.
void raw_frame(const Eigen::Vector2d& head_end,
               const Eigen::Ref<const Eigen::MatrixXd>& head_jacobian, double c, double s,
               double offset, const Eigen::RowVectorXd& heading_row,
               const Eigen::MatrixXd& heading_map, int k, const Eigen::VectorXd& r,
               MaterialFrame& frame) {
  const auto m = heading_map.cols();
  frame.position = head_end - offset * Eigen::Vector2d(c, s);
  frame.heading = heading_row.dot(r);
  frame.heading_jacobian = heading_row;
  frame.position_jacobian.resize(2, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double d = heading_map(k, j);
    frame.position_jacobian(0, j) = head_jacobian(0, j) + offset * s * d;
    frame.position_jacobian(1, j) = head_jacobian(1, j) - offset * c * d;
  }
}

}  // namespace

std::string format_shape(const Eigen::VectorXd& r) {
  std::ostringstream out;
  out.precision(6);
  out << '(';
  for (Eigen::Index i = 0; i < r.size(); ++i) out << (i ? ", " : "") << r(i);
  out << ')';
  return out.str();
}

void Body::evaluate(const Eigen::VectorXd& r, BodyState& state,
                    const std::vector<MaterialPoint>& material_points, bool segment_frames) const {
  if (r.size() != shape_dim()) {
    throw std::invalid_argument("shape r has " + std::to_string(r.size()) +
                                " coordinates, the body has " + std::to_string(shape_dim()));
  }
  if (!r.allFinite())
    throw std::invalid_argument("shape r = " + format_shape(r) + " is not finite");
  const int n = segment_count();
  const int q_count = static_cast<int>(node_.size());
  const int m = shape_dim();
  const int points = point_count();
  state.position.resize(2, points);
  state.tangent.resize(2, points);
  state.length.resize(points);
  state.position_jacobian.resize(segment_frames ? 0 : 2 * points, m);
  state.heading_jacobian.resize(segment_frames ? 0 : points, m);
  state.nodes.resize(2, n + 1);
  state.material.resize(material_points.size());
  state.segments.resize(segment_frames ? static_cast<std::size_t>(n) : 0);
  state.smooth = !modes_.empty();
  auto& jacobian = state.position_jacobian;
  const Eigen::VectorXd heading = heading_map_ * r;

  // Per-call scratch, in the chain's raw frame (head end of segment 1 at the origin, heading 0):
  // ∂(head end)/∂r, then the frame origin o, heading φ and their derivatives (rows x, y, φ).
  Eigen::Matrix3Xd scratch = Eigen::Matrix3Xd::Zero(3, 2 * m);
  auto head_jacobian = scratch.leftCols(m);
  auto frame_jacobian = scratch.rightCols(m);
  Eigen::Vector2d head_end = Eigen::Vector2d::Zero();
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double frame_heading = 0.0;
  double arc = 0.0;
  bool frame_found = frame_.kind == BodyFrame::Kind::com_mean;
  const double total_length = segment_length_.sum();

  for (int k = 0; k < n; ++k) {
    const double c = std::cos(heading(k));
    const double s = std::sin(heading(k));
    const double length = segment_length_(k);
    state.nodes.col(k) = head_end;
    for (std::size_t i = 0; i < material_points.size(); ++i) {
      const MaterialPoint& point = material_points[i];
      if (point.segment != k) continue;
      raw_frame(head_end, head_jacobian, c, s, point.offset, point.heading_row, heading_map_, k, r,
                state.material[i]);
    }
    if (segment_frames) {
      raw_frame(head_end, head_jacobian, c, s, 0.5 * length, heading_map_.row(k), heading_map_, k,
                r, state.segments[static_cast<std::size_t>(k)]);
    }
    for (int q = 0; q < q_count; ++q) {
      const int index = k * q_count + q;
      const double u = length * node_[static_cast<std::size_t>(q)];
      state.position(0, index) = head_end.x() - u * c;
      state.position(1, index) = head_end.y() - u * s;
      state.tangent(0, index) = c;
      state.tangent(1, index) = s;
      state.length(index) = length * weight_[static_cast<std::size_t>(q)];
      if (segment_frames) continue;
      // ∂p/∂r = ∂(head end)/∂r − u n ∂θ_k/∂r, n = (−sin, cos).
      for (int j = 0; j < m; ++j) {
        const double d = heading_map_(k, j);
        jacobian(2 * index, j) = head_jacobian(0, j) + u * s * d;
        jacobian(2 * index + 1, j) = head_jacobian(1, j) - u * c * d;
      }
    }
    if (frame_.kind == BodyFrame::Kind::com_mean) {
      // Length-weighted means of the segment centres and headings.
      const double w = length / total_length;
      origin += w * (head_end - 0.5 * length * Eigen::Vector2d(c, s));
      frame_heading += w * heading(k);
      for (int j = 0; j < m; ++j) {
        const double d = heading_map_(k, j);
        frame_jacobian(0, j) += w * (head_jacobian(0, j) + 0.5 * length * s * d);
        frame_jacobian(1, j) += w * (head_jacobian(1, j) - 0.5 * length * c * d);
        frame_jacobian(2, j) += w * d;
      }
    } else if (!frame_found && (frame_.s <= arc + length || k == n - 1)) {
      const double u = frame_.s - arc;
      origin = head_end - u * Eigen::Vector2d(c, s);
      frame_heading = heading(k);
      for (int j = 0; j < m; ++j) {
        const double d = heading_map_(k, j);
        frame_jacobian(0, j) = head_jacobian(0, j) + u * s * d;
        frame_jacobian(1, j) = head_jacobian(1, j) - u * c * d;
        frame_jacobian(2, j) = d;
      }
      frame_found = true;
    }
    head_end -= length * Eigen::Vector2d(c, s);
    for (int j = 0; j < m; ++j) {
      const double d = heading_map_(k, j);
      head_jacobian(0, j) += length * s * d;
      head_jacobian(1, j) -= length * c * d;
    }
    arc += length;
  }
  state.nodes.col(n) = head_end;
  if (frame_.offset) {
    // The frame moved by h = (b, β) in its own axes: o' = o + R(φ) b, φ' = φ + β.
    Eigen::Vector3d h;
    Eigen::Matrix3Xd dh(3, m);
    frame_.offset->evaluate(r, h, dh);
    const double c = std::cos(frame_heading);
    const double s = std::sin(frame_heading);
    const Eigen::Vector2d b(c * h.x() - s * h.y(), s * h.x() + c * h.y());
    origin += b;
    for (int j = 0; j < m; ++j) {
      // ∂o'/∂r = ∂o/∂r + R(φ) ∂b/∂r + J R(φ) b ∂φ/∂r.
      const double dphi = frame_jacobian(2, j);
      frame_jacobian(0, j) += c * dh(0, j) - s * dh(1, j) - b.y() * dphi;
      frame_jacobian(1, j) += s * dh(0, j) + c * dh(1, j) + b.x() * dphi;
      frame_jacobian(2, j) += dh(2, j);
    }
    frame_heading += h.z();
  }

  // p_b = R(−φ)(p − o); ∂p_b/∂r = R(−φ)(∂p/∂r − ∂o/∂r) − J p_b ∂φ/∂r, J the 90° rotation.
  const double c = std::cos(frame_heading);
  const double s = std::sin(frame_heading);
  auto to_body = [&](const Eigen::Vector2d& world) {
    const Eigen::Vector2d d = world - origin;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  for (int k = 0; k <= n; ++k) state.nodes.col(k) = to_body(state.nodes.col(k));
  state.heading = heading.array() - frame_heading;
  auto frame_to_body = [&](MaterialFrame& frame) {
    frame.position = to_body(frame.position);
    frame.heading -= frame_heading;
    frame.heading_jacobian -= frame_jacobian.row(2);
    for (int j = 0; j < m; ++j) {
      const double a = frame.position_jacobian(0, j) - frame_jacobian(0, j);
      const double b = frame.position_jacobian(1, j) - frame_jacobian(1, j);
      frame.position_jacobian(0, j) = c * a + s * b + frame.position.y() * frame_jacobian(2, j);
      frame.position_jacobian(1, j) = -s * a + c * b - frame.position.x() * frame_jacobian(2, j);
    }
  };
  for (MaterialFrame& frame : state.material) frame_to_body(frame);
  for (MaterialFrame& frame : state.segments) frame_to_body(frame);
  for (int index = 0; index < points; ++index) {
    const Eigen::Vector2d d = state.position.col(index) - origin;
    const Eigen::Vector2d p(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    state.position.col(index) = p;
    const Eigen::Vector2d t = state.tangent.col(index);
    state.tangent.col(index) = Eigen::Vector2d(c * t.x() + s * t.y(), -s * t.x() + c * t.y());
    if (segment_frames) continue;
    for (int j = 0; j < m; ++j) {
      const double a = jacobian(2 * index, j) - frame_jacobian(0, j);
      const double b = jacobian(2 * index + 1, j) - frame_jacobian(1, j);
      jacobian(2 * index, j) = c * a + s * b + p.y() * frame_jacobian(2, j);
      jacobian(2 * index + 1, j) = -s * a + c * b - p.x() * frame_jacobian(2, j);
    }
  }
  if (segment_frames) return;
  for (int j = 0; j < m; ++j) {
    for (int k = 0; k < n; ++k) {
      const double d = heading_map_(k, j) - frame_jacobian(2, j);
      for (int q = 0; q < q_count; ++q) state.heading_jacobian(k * q_count + q, j) = d;
    }
  }
}

void Body::position_hessians(const BodyState& state,
                             const std::vector<MaterialPoint>& material_points,
                             Eigen::MatrixXd& segments, Eigen::MatrixXd& material) const {
  const int n = segment_count();
  const int m = shape_dim();
  if (state.segments.size() != static_cast<std::size_t>(n) ||
      state.material.size() != material_points.size() || state.tangent.cols() != point_count() ||
      state.segments[0].position_jacobian.cols() != m) {
    throw std::invalid_argument(
        "position_hessians: the state was not evaluated with this body's segment frames and these "
        "material points");
  }
  if (!has_position_hessians()) {
    throw std::invalid_argument(
        "position_hessians: the body frame has an offset, whose second derivatives in r are not "
        "known");
  }
  const auto q_count = static_cast<int>(node_.size());
  // ∂φ/∂r of the frame's heading: each segment's heading Jacobian in the body frame is D_k − ∂φ/∂r.
  const Eigen::RowVectorXd frame_rate = heading_map_.row(0) - state.segments[0].heading_jacobian;
  // In the chain's raw frame a point `offset` behind segment k's head end is x = −Σ_{l<k} L_l u_l
  // − offset u_k, u_l the unit heading, so ∂²x/∂r_i∂r_j = Σ_{l<k} L_l D_li D_lj u_l + offset D_ki
  // D_kj u_k; R(−φ) u_l is the body-frame tangent t_l. `head` is that sum to segment k's head end
  // and `origin` the frame origin's, both turned into the body frame.
  Eigen::Matrix2Xd head = Eigen::Matrix2Xd::Zero(2, m * m);
  Eigen::Matrix2Xd origin = Eigen::Matrix2Xd::Zero(2, m * m);
  segments.resize(2 * n, m * m);
  material.resize(2 * static_cast<Eigen::Index>(material_points.size()), m * m);
  const double total_length = segment_length_.sum();
  bool frame_found = frame_.kind == BodyFrame::Kind::com_mean;
  double arc = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d t = state.tangent.col(k * q_count);
    const double length = segment_length_(k);
    const bool frame_here = !frame_found && (frame_.s <= arc + length || k == n - 1);
    for (int c = 0; c < m * m; ++c) {
      const Eigen::Vector2d turn = heading_map_(k, c / m) * heading_map_(k, c % m) * t;
      auto behind_head = [&](double offset) -> Eigen::Vector2d {
        return head.col(c) + offset * turn;
      };
      segments.block<2, 1>(2 * k, c) = behind_head(0.5 * length);
      for (std::size_t i = 0; i < material_points.size(); ++i) {
        const MaterialPoint& point = material_points[i];
        if (point.segment == k) {
          material.block<2, 1>(2 * static_cast<Eigen::Index>(i), c) = behind_head(point.offset);
        }
      }
      if (frame_.kind == BodyFrame::Kind::com_mean) {
        origin.col(c) += (length / total_length) * segments.block<2, 1>(2 * k, c);
      } else if (frame_here) {
        origin.col(c) = behind_head(frame_.s - arc);
      }
      head.col(c) += length * turn;
    }
    frame_found = frame_found || frame_here;
    arc += length;
  }
  // p = R(−φ)(x − o): ∂²p/∂r_i∂r_j = R(−φ)(∂²x − ∂²o) − φ_j J ∂p/∂r_i − φ_i J ∂p/∂r_j + φ_i φ_j p,
  // J the quarter turn, with φ linear in r.
  auto quarter_turn = [](const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); };
  auto to_body = [&](const MaterialFrame& frame, Eigen::MatrixXd& hessians, Eigen::Index row) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        const int c = i * m + j;
        hessians.block<2, 1>(row, c) +=
            -origin.col(c) - frame_rate(j) * quarter_turn(frame.position_jacobian.col(i)) -
            frame_rate(i) * quarter_turn(frame.position_jacobian.col(j)) +
            frame_rate(i) * frame_rate(j) * frame.position;
      }
    }
  };
  for (int k = 0; k < n; ++k) to_body(state.segments[static_cast<std::size_t>(k)], segments, 2 * k);
  for (std::size_t i = 0; i < material_points.size(); ++i) {
    to_body(state.material[i], material, 2 * static_cast<Eigen::Index>(i));
  }
}

}  // namespace undulate::mechanics
