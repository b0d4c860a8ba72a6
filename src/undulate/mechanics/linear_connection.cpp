#include "undulate/mechanics/linear_connection.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <Eigen/LU>

#include "undulate/core/runtime_library.hpp"
#include "undulate/core/se2.hpp"
#include "undulate/mechanics/detail/vector_copies.hpp"

#if defined(__x86_64__) && defined(__GLIBC__)
#include <immintrin.h>
#define UNDULATE_VECTOR_MATH 1
#endif

namespace undulate::mechanics {
namespace {

using detail::Lanes;

#if defined(__GNUC__) && !defined(__clang__)
// The lane helpers pass vectors by value, always inlined into one copy per instruction set: no
// call, so no calling convention, ever carries them.
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

// The slots of Workspace::arrays: per segment (padded_segments + kLaneMultiple each, room for
// the n + 1 nodes and a last lane), then per point (padded_points each).
enum SegmentSlot : int {
  theta,
  cosine,
  sine,
  step_x,  // node k → k + 1 is −step, and its shape derivative ±step_d
  step_y,
  step_dx_1,
  step_dy_1,
  step_dx_2,
  step_dy_2,
  node_x,  // segment k's head end in the chain's raw frame (head end of segment 1 at the origin,
  node_y,  // heading 0), and its shape derivatives
  node_dx_1,
  node_dy_1,
  node_dx_2,
  node_dy_2,
  kSegmentSlots
};
enum PointSlot : int {
  // With several points a segment: each point's segment's node and tangent.
  point_node_x,
  point_node_y,
  point_node_dx_1,
  point_node_dy_1,
  point_node_dx_2,
  point_node_dy_2,
  point_cosine,
  point_sine,
  // In the body frame, as the curl sums need them.
  body_x,
  body_y,
  drag_xx,  // the point's drag w W(t), symmetric
  drag_xy,
  drag_yy,
  body_dx_1,
  body_dy_1,
  body_dx_2,
  body_dy_2,
  body_heading_1,  // ∂θ/∂r₁ in the body frame, D_k1 − ∂φ/∂r₁
  body_heading_2,
  kPointSlots
};

// The body frame at one shape in the raw frame: origin o, heading φ and their shape derivatives.
struct Frame {
  double x = 0.0, y = 0.0, heading = 0.0;
  double dx[2] = {0.0, 0.0}, dy[2] = {0.0, 0.0}, dheading[2] = {0.0, 0.0};
  // cos φ and sin φ, once the chain has set φ.
  double cos = 1.0, sin = 0.0;
};

// K's upper triangle (00, 01, 02, 11, 12, 22) and C's columns, as sums over the points.
struct Sums {
  double k[6] = {};
  double c[2][3] = {};
};

template <int W>
[[gnu::always_inline]] inline Lanes<W> load(const double* p) {
  Lanes<W> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <int W>
[[gnu::always_inline]] inline void store(double* p, const Lanes<W>& v) {
  std::memcpy(p, &v, sizeof v);
}
template <int W>
[[gnu::always_inline]] inline double lane_sum(const Lanes<W>& v) {
  double sum = v[0];
  for (int l = 1; l < W; ++l) sum += v[l];
  return sum;
}

// One segment slot's array, or one point slot's.
struct Arrays {
  double* base;
  int segment_stride;
  int point_stride;
  double* operator()(SegmentSlot slot) const {
    return base + static_cast<std::ptrdiff_t>(slot) * segment_stride;
  }
  double* operator()(PointSlot slot) const {
    return base + static_cast<std::ptrdiff_t>(kSegmentSlots) * segment_stride +
           static_cast<std::ptrdiff_t>(slot) * point_stride;
  }
};

using Layout = LinearConnection::Layout;

struct VectorMath;

// θ_k = D_k1 r₁ + D_k2 r₂ of every segment, with its cosine and sine (the vector functions'
// copies below).
[[gnu::always_inline]] inline void headings(const Layout& l, const Arrays& a, double r1, double r2,
                                            const VectorMath* /*math*/) {
  for (int k = 0; k < l.padded_segments; ++k) {
    const double angle =
        l.map_1[static_cast<std::size_t>(k)] * r1 + l.map_2[static_cast<std::size_t>(k)] * r2;
    a(theta)[k] = angle;
    a(cosine)[k] = std::cos(angle);
    a(sine)[k] = std::sin(angle);
  }
}

#if UNDULATE_VECTOR_MATH
// glibc's vector math library (libmvec, within 4 ulp), by the x86-64 vector function ABI: cos and
// sin of 4 doubles (AVX2) or 8 (AVX-512). Loaded with the first LinearConnection
// (core/runtime_library.hpp) rather than linked: only linear fields use these. Null where it
// cannot be loaded: the copies then take the scalar cos and sin.
struct VectorMath {
  __m256d (*cos4)(__m256d);
  __m256d (*sin4)(__m256d);
  __m512d (*cos8)(__m512d);
  __m512d (*sin8)(__m512d);
};

const VectorMath* vector_math() {
  static const VectorMath* const math = []() -> const VectorMath* {
    std::string error;
    const auto library = RuntimeLibrary::open("libmvec.so.1", false, error);
    if (!library) return nullptr;
    static VectorMath functions;
    const auto symbol = [&](auto& target, const char* name) {
      target = library->find<std::remove_reference_t<decltype(target)>>(name);
      return target != nullptr;
    };
    if (symbol(functions.cos4, "_ZGVdN4v_cos") && symbol(functions.sin4, "_ZGVdN4v_sin") &&
        symbol(functions.cos8, "_ZGVeN8v_cos") && symbol(functions.sin8, "_ZGVeN8v_sin")) {
      return &functions;
    }
    return nullptr;
  }();
  return math;
}

template <int W, class Vector>
[[gnu::always_inline]] inline void vector_headings(const Layout& l, const Arrays& a, double r1,
                                                   double r2, Vector (*cos)(Vector),
                                                   Vector (*sin)(Vector)) {
  for (int k = 0; k < l.padded_segments; k += W) {
    const Lanes<W> angle = load<W>(l.map_1.data() + k) * r1 + load<W>(l.map_2.data() + k) * r2;
    store<W>(a(theta) + k, angle);
    Vector x;
    std::memcpy(&x, &angle, sizeof x);
    const Vector c = cos(x), s = sin(x);
    std::memcpy(a(cosine) + k, &c, sizeof c);
    std::memcpy(a(sine) + k, &s, sizeof s);
  }
}

[[gnu::always_inline]] inline void headings_avx2(const Layout& l, const Arrays& a, double r1,
                                                 double r2, const VectorMath* math) {
  if (math == nullptr) return headings(l, a, r1, r2, math);
  vector_headings<4>(l, a, r1, r2, math->cos4, math->sin4);
}
[[gnu::always_inline]] inline void headings_avx512(const Layout& l, const Arrays& a, double r1,
                                                   double r2, const VectorMath* math) {
  if (math == nullptr) return headings(l, a, r1, r2, math);
  vector_headings<8>(l, a, r1, r2, math->cos8, math->sin8);
}
#else
struct VectorMath {};
const VectorMath* vector_math() {
  return nullptr;
}
[[gnu::always_inline]] inline void headings_avx2(const Layout& l, const Arrays& a, double r1,
                                                 double r2, const VectorMath* math) {
  headings(l, a, r1, r2, math);
}
[[gnu::always_inline]] inline void headings_avx512(const Layout& l, const Arrays& a, double r1,
                                                   double r2, const VectorMath* math) {
  headings(l, a, r1, r2, math);
}
#endif

// The chain's head ends and their shape derivatives in its raw frame (Body::evaluate's recursion
// for m = 2: the steps in lanes, their running sums along the chain), and the body frame.
template <int W>
[[gnu::always_inline]] inline void chain(const Layout& l, const Arrays& a, Frame& frame) {
  const double* map_1 = l.map_1.data();
  const double* map_2 = l.map_2.data();
  for (int k = 0; k < l.padded_segments; k += W) {
    const Lanes<W> length = load<W>(l.length.data() + k);
    const Lanes<W> lc = length * load<W>(a(cosine) + k), ls = length * load<W>(a(sine) + k);
    const Lanes<W> d1 = load<W>(map_1 + k), d2 = load<W>(map_2 + k);
    store<W>(a(step_x) + k, lc);
    store<W>(a(step_y) + k, ls);
    store<W>(a(step_dx_1) + k, ls * d1);
    store<W>(a(step_dy_1) + k, lc * d1);
    store<W>(a(step_dx_2) + k, ls * d2);
    store<W>(a(step_dy_2) + k, lc * d2);
  }
  {
    const double* __restrict sx = a(step_x);
    const double* __restrict sy = a(step_y);
    const double* __restrict sdx1 = a(step_dx_1);
    const double* __restrict sdy1 = a(step_dy_1);
    const double* __restrict sdx2 = a(step_dx_2);
    const double* __restrict sdy2 = a(step_dy_2);
    double* __restrict nx = a(node_x);
    double* __restrict ny = a(node_y);
    double* __restrict ndx1 = a(node_dx_1);
    double* __restrict ndy1 = a(node_dy_1);
    double* __restrict ndx2 = a(node_dx_2);
    double* __restrict ndy2 = a(node_dy_2);
    double x = 0.0, y = 0.0, dx1 = 0.0, dy1 = 0.0, dx2 = 0.0, dy2 = 0.0;
    const int n = l.segments;
    for (int k = 0; k < n; ++k) {
      nx[k] = x;
      ny[k] = y;
      ndx1[k] = dx1;
      ndy1[k] = dy1;
      ndx2[k] = dx2;
      ndy2[k] = dy2;
      x -= sx[k];
      y -= sy[k];
      dx1 += sdx1[k];
      dy1 -= sdy1[k];
      dx2 += sdx2[k];
      dy2 -= sdy2[k];
    }
    for (int k = n; k < l.padded_segments + W; ++k) {
      const bool last = k == n;
      nx[k] = last ? x : 0.0;
      ny[k] = last ? y : 0.0;
      ndx1[k] = last ? dx1 : 0.0;
      ndy1[k] = last ? dy1 : 0.0;
      ndx2[k] = last ? dx2 : 0.0;
      ndy2[k] = last ? dy2 : 0.0;
    }
  }
  frame.dheading[0] = l.frame_rate[0];
  frame.dheading[1] = l.frame_rate[1];
  if (!l.centre_of_mass_frame) {
    const auto k = static_cast<std::size_t>(l.frame_segment);
    const double u = l.frame_offset, c = a(cosine)[k], s = a(sine)[k];
    frame.x = a(node_x)[k] - u * c;
    frame.y = a(node_y)[k] - u * s;
    frame.heading = a(theta)[k];
    frame.dx[0] = a(node_dx_1)[k] + u * s * map_1[k];
    frame.dy[0] = a(node_dy_1)[k] - u * c * map_1[k];
    frame.dx[1] = a(node_dx_2)[k] + u * s * map_2[k];
    frame.dy[1] = a(node_dy_2)[k] - u * c * map_2[k];
    return;
  }
  // Length-weighted means of the segment centres and headings.
  Lanes<W> x{}, y{}, heading{}, dx1{}, dy1{}, dx2{}, dy2{};
  for (int k = 0; k < l.padded_segments; k += W) {
    const Lanes<W> w = load<W>(l.frame_weight.data() + k), h = load<W>(l.half_length.data() + k);
    const Lanes<W> hc = h * load<W>(a(cosine) + k), hs = h * load<W>(a(sine) + k);
    const Lanes<W> d1 = load<W>(map_1 + k), d2 = load<W>(map_2 + k);
    x += w * (load<W>(a(node_x) + k) - hc);
    y += w * (load<W>(a(node_y) + k) - hs);
    heading += w * load<W>(a(theta) + k);
    dx1 += w * (load<W>(a(node_dx_1) + k) + hs * d1);
    dy1 += w * (load<W>(a(node_dy_1) + k) - hc * d1);
    dx2 += w * (load<W>(a(node_dx_2) + k) + hs * d2);
    dy2 += w * (load<W>(a(node_dy_2) + k) - hc * d2);
  }
  frame.x = lane_sum<W>(x);
  frame.y = lane_sum<W>(y);
  frame.heading = lane_sum<W>(heading);
  frame.dx[0] = lane_sum<W>(dx1);
  frame.dy[0] = lane_sum<W>(dy1);
  frame.dx[1] = lane_sum<W>(dx2);
  frame.dy[1] = lane_sum<W>(dy2);
}

// Where each point's segment's node and tangent are read: the segment arrays themselves with one
// point a segment, else copies, one per point.
struct PointInputs {
  const double *node_x, *node_y, *node_dx_1, *node_dy_1, *node_dx_2, *node_dy_2, *cosine, *sine;
};

PointInputs point_inputs(const Layout& l, const Arrays& a) {
  if (l.points_per_segment == 1) {
    return {a(node_x),    a(node_y),    a(node_dx_1), a(node_dy_1),
            a(node_dx_2), a(node_dy_2), a(cosine),    a(sine)};
  }
  const SegmentSlot from[8] = {node_x,    node_y,    node_dx_1, node_dy_1,
                               node_dx_2, node_dy_2, cosine,    sine};
  const PointSlot to[8] = {point_node_x,    point_node_y,    point_node_dx_1, point_node_dy_1,
                           point_node_dx_2, point_node_dy_2, point_cosine,    point_sine};
  for (int slot = 0; slot < 8; ++slot) {
    const double* segment = a(from[slot]);
    double* point = a(to[slot]);
    int i = 0;
    for (int k = 0; k < l.segments; ++k) {
      for (int q = 0; q < l.points_per_segment; ++q) point[i++] = segment[k];
    }
    for (; i < l.padded_points; ++i) point[i] = 0.0;
  }
  return {a(point_node_x),    a(point_node_y),    a(point_node_dx_1), a(point_node_dy_1),
          a(point_node_dx_2), a(point_node_dy_2), a(point_cosine),    a(point_sine)};
}

// The points in the body frame, their drags, and K and C summed over them, W points at a time.
template <int W>
[[gnu::always_inline]] inline void stiffness_lanes(const Layout& l, const Arrays& a,
                                                   const PointInputs& in, const Frame& frame,
                                                   Sums& out) {
  const double c = frame.cos, s = frame.sin;
  const double along = l.along, across = l.across;
  Lanes<W> k00{}, k01{}, k02{}, k11{}, k12{}, k22{}, c0[2]{}, c1[2]{}, c2[2]{};
  for (int i = 0; i < l.padded_points; i += W) {
    // The point u behind its segment's head end: p = node − u t, ∂p/∂r = ∂node/∂r − u n D_k.
    const Lanes<W> u = load<W>(l.offset.data() + i);
    const Lanes<W> rtx = load<W>(in.cosine + i), rty = load<W>(in.sine + i);
    const Lanes<W> us = u * rty, uc = u * rtx;
    const Lanes<W> d[2] = {load<W>(l.point_map_1.data() + i), load<W>(l.point_map_2.data() + i)};
    const Lanes<W> raw_dx[2] = {load<W>(in.node_dx_1 + i) + us * d[0],
                                load<W>(in.node_dx_2 + i) + us * d[1]};
    const Lanes<W> raw_dy[2] = {load<W>(in.node_dy_1 + i) - uc * d[0],
                                load<W>(in.node_dy_2 + i) - uc * d[1]};
    // p_b = R(−φ)(p − o); t_b = R(−φ) t; ∂p_b/∂r = R(−φ)(∂p/∂r − ∂o/∂r) − J p_b ∂φ/∂r.
    const Lanes<W> dx = (load<W>(in.node_x + i) - uc) - frame.x;
    const Lanes<W> dy = (load<W>(in.node_y + i) - us) - frame.y;
    const Lanes<W> px = c * dx + s * dy, py = -s * dx + c * dy;
    const Lanes<W> tx = c * rtx + s * rty, ty = -s * rtx + c * rty;
    // w W(t) = −w (α t tᵀ + β n nᵀ), n = (−t_y, t_x).
    const Lanes<W> w = load<W>(l.weight.data() + i);
    const Lanes<W> wxx = w * -(along * tx * tx + across * ty * ty);
    const Lanes<W> wxy = w * -(along * tx * ty - across * ty * tx);
    const Lanes<W> wyy = w * -(along * ty * ty + across * tx * tx);
    // G = [I | J p], J p = (−p_y, p_x): K += Gᵀ W G, C_j += Gᵀ W ∂p/∂r_j.
    const Lanes<W> turn_x = -wxx * py + wxy * px, turn_y = -wxy * py + wyy * px;
    k00 += wxx;
    k01 += wxy;
    k02 += turn_x;
    k11 += wyy;
    k12 += turn_y;
    k22 += -py * turn_x + px * turn_y;
    store<W>(a(body_x) + i, px);
    store<W>(a(body_y) + i, py);
    store<W>(a(drag_xx) + i, wxx);
    store<W>(a(drag_xy) + i, wxy);
    store<W>(a(drag_yy) + i, wyy);
    for (int j = 0; j < 2; ++j) {
      const Lanes<W> ax = raw_dx[j] - frame.dx[j], ay = raw_dy[j] - frame.dy[j];
      const Lanes<W> qx = c * ax + s * ay + py * frame.dheading[j];
      const Lanes<W> qy = -s * ax + c * ay - px * frame.dheading[j];
      c0[j] += wxx * qx + wxy * qy;
      c1[j] += wxy * qx + wyy * qy;
      c2[j] += turn_x * qx + turn_y * qy;
      store<W>(a(j == 0 ? body_dx_1 : body_dx_2) + i, qx);
      store<W>(a(j == 0 ? body_dy_1 : body_dy_2) + i, qy);
      store<W>(a(j == 0 ? body_heading_1 : body_heading_2) + i, d[j] - frame.dheading[j]);
    }
  }
  const Lanes<W>* k[6] = {&k00, &k01, &k02, &k11, &k12, &k22};
  for (int e = 0; e < 6; ++e) out.k[e] = lane_sum<W>(*k[e]);
  for (int j = 0; j < 2; ++j) {
    out.c[j][0] = lane_sum<W>(c0[j]);
    out.c[j][1] = lane_sum<W>(c1[j]);
    out.c[j][2] = lane_sum<W>(c2[j]);
  }
}

// Σ ε_ij ∂_i(K A + C)_j at fixed A (linear_exterior_derivative's sum), W points at a time.
template <int W>
[[gnu::always_inline]] inline void curl_lanes(const Layout& l, const Arrays& arrays,
                                              const Eigen::Matrix<double, 3, 2>& a,
                                              Eigen::Vector3d& curl) {
  auto at = [&](PointSlot slot, int i) { return load<W>(arrays(slot) + i); };
  const double a1x = a(0, 0), a1y = a(1, 0), a1t = a(2, 0);
  const double a2x = a(0, 1), a2y = a(1, 1), a2t = a(2, 1);
  Lanes<W> sum_x{}, sum_y{}, sum_t{};
  for (int i = 0; i < l.padded_points; i += W) {
    const Lanes<W> px = at(body_x, i), py = at(body_y, i);
    const Lanes<W> wxx = at(drag_xx, i), wxy = at(drag_xy, i), wyy = at(drag_yy, i);
    const Lanes<W> dx1 = at(body_dx_1, i), dy1 = at(body_dy_1, i);
    const Lanes<W> dx2 = at(body_dx_2, i), dy2 = at(body_dy_2, i);
    const Lanes<W> h1 = at(body_heading_1, i), h2 = at(body_heading_2, i);
    // v_j = G A_j + ∂p/∂r_j, f_j = W v_j.
    const Lanes<W> v1x = a1x - a1t * py + dx1, v1y = a1y + a1t * px + dy1;
    const Lanes<W> v2x = a2x - a2t * py + dx2, v2y = a2y + a2t * px + dy2;
    const Lanes<W> f1x = wxx * v1x + wxy * v1y, f1y = wxy * v1x + wyy * v1y;
    const Lanes<W> f2x = wxx * v2x + wxy * v2y, f2y = wxy * v2x + wyy * v2y;
    // ∂_i W = ∂_iθ (J W − W J): the law turns with the tangent.
    const Lanes<W> turn_x = h1 * v2x - h2 * v1x, turn_y = h1 * v2y - h2 * v1y;
    const Lanes<W> twist = wxy + wxy, stretch = wxx - wyy;
    // ∂_i(G A_j) = A_θj J ∂_ip.
    const Lanes<W> qx = a2t * dx1 - a1t * dx2, qy = a2t * dy1 - a1t * dy2;
    const Lanes<W> fx = -twist * turn_x + stretch * turn_y + (-wxx * qy + wxy * qx);
    const Lanes<W> fy = stretch * turn_x + twist * turn_y + (-wxy * qy + wyy * qx);
    // ∂_i Gᵀ f = (0, 0, ∂_ip × f).
    sum_x += fx;
    sum_y += fy;
    sum_t += (px * fy - py * fx) + (dx1 * f2y - dy1 * f2x) - (dx2 * f1y - dy2 * f1x);
  }
  curl = {lane_sum<W>(sum_x), lane_sum<W>(sum_y), lane_sum<W>(sum_t)};
}

}  // namespace

bool LinearConnection::has_vector_functions() {
  return vector_math() != nullptr;
}

bool LinearConnection::supports(const Model& model) {
  if (model.body.shape_dim() != 2 || !model.limbs.empty() || model.body.frame().offset) {
    return false;
  }
  return std::visit(
      [](const auto& law) {
        if constexpr (std::decay_t<decltype(law)>::is_linear()) {
          const Eigen::Matrix2d drag = law.linear_drag(Eigen::Vector2d::UnitX());
          return drag(0, 1) == 0.0 && drag(1, 0) == 0.0;
        } else {
          return false;
        }
      },
      model.law);
}

LinearConnection::LinearConnection(const Model& model, VectorIsa isa) : isa_(isa) {
  if (!supports(model)) {
    throw std::invalid_argument(model.name +
                                ": LinearConnection needs a limbless model with a 2-D shape "
                                "space, a linear trunk law and a body frame without an offset");
  }
  if (!mechanics::supports(isa)) {
    throw std::invalid_argument(std::string("LinearConnection: this processor does not support ") +
                                name(isa));
  }
  vector_math();  // loaded now, not by the first shape's evaluation
  const Body& body = model.body;
  Layout& l = layout_;
  l.segments = body.segment_count();
  l.points_per_segment = static_cast<int>(body.point_offsets().size());
  auto padded = [](int count) {
    return (count + kLaneMultiple - 1) / kLaneMultiple * kLaneMultiple;
  };
  l.padded_segments = padded(l.segments);
  l.padded_points = padded(body.point_count());
  for (auto* v : {&l.map_1, &l.map_2, &l.length, &l.half_length, &l.frame_weight}) {
    v->assign(static_cast<std::size_t>(l.padded_segments), 0.0);
  }
  for (auto* v : {&l.offset, &l.weight, &l.point_map_1, &l.point_map_2}) {
    v->assign(static_cast<std::size_t>(l.padded_points), 0.0);
  }
  const double total_length = body.segment_lengths().sum();
  for (int k = 0; k < l.segments; ++k) {
    const auto s = static_cast<std::size_t>(k);
    l.map_1[s] = body.heading_map()(k, 0);
    l.map_2[s] = body.heading_map()(k, 1);
    l.length[s] = body.segment_lengths()(k);
    l.half_length[s] = 0.5 * l.length[s];
    l.frame_weight[s] = l.length[s] / total_length;
    for (int q = 0; q < l.points_per_segment; ++q) {
      const auto i = static_cast<std::size_t>(k * l.points_per_segment + q);
      l.offset[i] = l.length[s] * body.point_offsets()[static_cast<std::size_t>(q)];
      l.weight[i] = l.length[s] * body.point_weights()[static_cast<std::size_t>(q)];
      l.point_map_1[i] = l.map_1[s];
      l.point_map_2[i] = l.map_2[s];
    }
  }
  std::visit(
      [&](const auto& law) {
        if constexpr (std::decay_t<decltype(law)>::is_linear()) {
          const Eigen::Matrix2d drag = law.linear_drag(Eigen::Vector2d::UnitX());
          l.along = -drag(0, 0);
          l.across = -drag(1, 1);
        }
      },
      model.law);
  const BodyFrame& frame = body.frame();
  l.centre_of_mass_frame = frame.kind == BodyFrame::Kind::com_mean;
  if (l.centre_of_mass_frame) {
    for (int k = 0; k < l.segments; ++k) {
      const auto s = static_cast<std::size_t>(k);
      l.frame_rate[0] += l.frame_weight[s] * l.map_1[s];
      l.frame_rate[1] += l.frame_weight[s] * l.map_2[s];
    }
    return;
  }
  // The segment Body::evaluate takes the material point on (the first reaching it).
  double arc = 0.0;
  for (int k = 0; k < l.segments; ++k) {
    const double length = l.length[static_cast<std::size_t>(k)];
    if (frame.s <= arc + length || k == l.segments - 1) {
      l.frame_segment = k;
      l.frame_offset = frame.s - arc;
      l.frame_rate[0] = l.map_1[static_cast<std::size_t>(k)];
      l.frame_rate[1] = l.map_2[static_cast<std::size_t>(k)];
      break;
    }
    arc += length;
  }
}

void LinearConnection::evaluate(const Eigen::Vector2d& r, Workspace& workspace,
                                Eigen::Matrix<double, 3, 2>& connection,
                                HeightFunction& height) const {
  if (!r.allFinite()) {
    throw std::invalid_argument("shape r = " + format_shape(r) + " is not finite");
  }
  const Layout& l = layout_;
  const int n = l.segments;
  const Arrays arrays{nullptr, l.padded_segments + kLaneMultiple, l.padded_points};
  workspace.arrays.resize(static_cast<std::size_t>(kSegmentSlots * arrays.segment_stride +
                                                   kPointSlots * arrays.point_stride));
  const Arrays a{workspace.arrays.data(), arrays.segment_stride, arrays.point_stride};

  detail::run_on<&headings, &headings_avx2, &headings_avx512>(isa_, l, a, r.x(), r.y(),
                                                              vector_math());
  Frame frame;
  detail::run_on<&chain<4>, &chain<4>, &chain<8>>(isa_, l, a, frame);
  frame.cos = std::cos(frame.heading);
  frame.sin = std::sin(frame.heading);
  const PointInputs inputs = point_inputs(l, a);
  Sums sums;
  detail::run_on<&stiffness_lanes<4>, &stiffness_lanes<4>, &stiffness_lanes<8>>(isa_, l, a, inputs,
                                                                                frame, sums);
  Eigen::Matrix3d stiffness;
  stiffness << sums.k[0], sums.k[1], sums.k[2], sums.k[1], sums.k[3], sums.k[4], sums.k[2],
      sums.k[4], sums.k[5];
  Eigen::Matrix<double, 3, 2> coupling;
  for (int j = 0; j < 2; ++j) {
    coupling.col(j) = Eigen::Vector3d(sums.c[j][0], sums.c[j][1], sums.c[j][2]);
  }
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(stiffness);
  connection = -lu.solve(coupling);
  Eigen::Vector3d curl;
  detail::run_on<&curl_lanes<4>, &curl_lanes<4>, &curl_lanes<8>>(isa_, l, a, connection, curl);
  height.exterior_derivative = -lu.solve(curl);
  height.bracket =
      bracket(Twist::from_vector(connection.col(0)), Twist::from_vector(connection.col(1)))
          .vector();
  height.total = height.exterior_derivative + height.bracket;
  height.derivative_r1.resize(3, 0);

  // The segments' end points and headings in the body frame.
  workspace.nodes.resize(2, n + 1);
  workspace.heading.resize(n);
  const double c = frame.cos, s = frame.sin;
  for (int k = 0; k <= n; ++k) {
    const double dx = a(node_x)[k] - frame.x, dy = a(node_y)[k] - frame.y;
    workspace.nodes(0, k) = c * dx + s * dy;
    workspace.nodes(1, k) = -s * dx + c * dy;
  }
  for (int k = 0; k < n; ++k) workspace.heading(k) = a(theta)[k] - frame.heading;
}

}  // namespace undulate::mechanics
