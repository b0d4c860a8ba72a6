#include "undulate/kinematics/clean.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "undulate/core/error.hpp"

namespace undulate::kinematics {
namespace {

// The median of values[0, n), which it reorders (a window's few values by insertion).
double median(double* values, int n) {
  if (n <= 16) {
    for (int i = 1; i < n; ++i) {
      const double v = values[i];
      int j = i;
      for (; j > 0 && values[j - 1] > v; --j) values[j] = values[j - 1];
      values[j] = v;
    }
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  }
  std::nth_element(values, values + n / 2, values + n);
  const double upper = values[n / 2];
  if (n % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values, values + n / 2));
}

// Marks point p's outliers in time invalid (OutlierRejection), judged on its valid positions as
// they were before any was marked; returns how many it marked.
long reject_outliers(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, int p,
                     const OutlierRejection& outliers, std::vector<bool>& valid) {
  const int frames = static_cast<int>(x.rows());
  const int half = outliers.window / 2;
  const double* px = x.col(p).data();
  const double* py = y.col(p).data();
  // The valid frames' indices and positions, in order: a window is a run of them.
  std::vector<int> index;
  std::vector<double> vx, vy;
  index.reserve(static_cast<std::size_t>(frames));
  vx.reserve(static_cast<std::size_t>(frames));
  vy.reserve(static_cast<std::size_t>(frames));
  for (int t = 0; t < frames; ++t) {
    if (!valid[static_cast<std::size_t>(t)]) continue;
    index.push_back(t);
    vx.push_back(px[t]);
    vy.push_back(py[t]);
  }
  const auto n = static_cast<int>(index.size());
  const double limit = outliers.distance * outliers.distance;
  std::array<double, kMaxOutlierWindow> xs{}, ys{};
  long rejected = 0;
  for (int i = 0; i < n; ++i) {
    const int t = index[static_cast<std::size_t>(i)];
    // The `window` valid positions nearest to t, centred on it where the trial and its gaps allow
    // (shifted at the ends and beside a gap, so that a glitch there is outvoted too), within
    // window − 1 frames of t: [first, last).
    int first = std::max(0, std::min(i - half, n - outliers.window));
    int last = std::min(n, first + outliers.window);
    while (index[static_cast<std::size_t>(first)] < t - (outliers.window - 1)) ++first;
    while (index[static_cast<std::size_t>(last - 1)] > t + (outliers.window - 1)) --last;
    const int count = last - first;
    if (count < 3) continue;
    // Where the window's positions differ from this one by at most spread_x in x and spread_y in
    // y, so do the medians: with spread_x² + spread_y² ≤ distance², not an outlier, and no sort
    // needed (most points, in a clean trial).
    double spread_x = 0.0, spread_y = 0.0;
    for (int u = first; u < last; ++u) {
      spread_x = std::max(
          spread_x, std::abs(vx[static_cast<std::size_t>(u)] - vx[static_cast<std::size_t>(i)]));
      spread_y = std::max(
          spread_y, std::abs(vy[static_cast<std::size_t>(u)] - vy[static_cast<std::size_t>(i)]));
    }
    if (spread_x * spread_x + spread_y * spread_y <= limit) continue;
    std::copy_n(vx.begin() + first, count, xs.begin());
    std::copy_n(vy.begin() + first, count, ys.begin());
    const double dx = vx[static_cast<std::size_t>(i)] - median(xs.data(), count);
    const double dy = vy[static_cast<std::size_t>(i)] - median(ys.data(), count);
    // Squared: coordinates past ±1e154 overflow to inf, which only makes the point an outlier.
    if (dx * dx + dy * dy > limit) {
      valid[static_cast<std::size_t>(t)] = false;
      ++rejected;
    }
  }
  return rejected;
}

}  // namespace

double median_polyline_length(const io::TrackSet& tracks, const std::vector<int>& columns,
                              double pcutoff) {
  std::vector<double> lengths;
  for (int t = 0; t < tracks.frame_count(); ++t) {
    double length = 0.0;
    bool complete = true;
    for (std::size_t i = 0; i < columns.size() && complete; ++i) {
      const int c = columns[i];
      complete = std::isfinite(tracks.x(t, c)) && std::isfinite(tracks.y(t, c)) &&
                 tracks.likelihood(t, c) >= pcutoff;
      if (complete && i > 0) {
        const int b = columns[i - 1];
        length += std::hypot(tracks.x(t, c) - tracks.x(t, b), tracks.y(t, c) - tracks.y(t, b));
      }
    }
    if (complete) lengths.push_back(length);
  }
  if (lengths.empty()) return std::numeric_limits<double>::quiet_NaN();
  return median(lengths.data(), static_cast<int>(lengths.size()));
}

CleanTracks clean_tracks(const io::TrackSet& tracks, const std::vector<int>& columns,
                         double pcutoff, int max_gap, bool y_down,
                         const OutlierRejection& outliers) {
  if (!valid_outlier_window(outliers.window)) {
    throw std::invalid_argument("clean_tracks: outlier window " + std::to_string(outliers.window) +
                                ": must be 0 (none) or odd in [3, " +
                                std::to_string(kMaxOutlierWindow) + "]");
  }
  if (outliers.window != 0 && !(outliers.distance > 0.0 && std::isfinite(outliers.distance))) {
    throw std::invalid_argument("clean_tracks: outlier distance " +
                                format_number(outliers.distance) + ": must be positive and finite");
  }
  const int frames = tracks.frame_count();
  const auto points = static_cast<int>(columns.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  CleanTracks out;
  out.x.resize(frames, points);
  out.y.resize(frames, points);
  for (int p = 0; p < points; ++p) {
    const int c = columns[static_cast<std::size_t>(p)];
    std::vector<bool> valid(static_cast<std::size_t>(frames));
    for (int t = 0; t < frames; ++t) {
      const bool ok = std::isfinite(tracks.x(t, c)) && std::isfinite(tracks.y(t, c)) &&
                      tracks.likelihood(t, c) >= pcutoff;
      valid[static_cast<std::size_t>(t)] = ok;
      out.x(t, p) = ok ? tracks.x(t, c) : kNaN;
      out.y(t, p) = ok ? (y_down ? -tracks.y(t, c) : tracks.y(t, c)) : kNaN;
      if (!ok) ++out.points_dropped;
    }
    if (outliers.window > 0) {
      out.points_rejected += reject_outliers(out.x, out.y, p, outliers, valid);
      for (int t = 0; t < frames; ++t) {
        if (valid[static_cast<std::size_t>(t)]) continue;
        out.x(t, p) = kNaN;
        out.y(t, p) = kNaN;
      }
    }
    int last_valid = -1;
    for (int t = 0; t < frames; ++t) {
      if (!valid[static_cast<std::size_t>(t)]) continue;
      const int gap = t - last_valid - 1;
      if (last_valid >= 0 && gap > 0 && gap <= max_gap) {
        for (int g = last_valid + 1; g < t; ++g) {
          const double u = static_cast<double>(g - last_valid) / (t - last_valid);
          out.x(g, p) = (1 - u) * out.x(last_valid, p) + u * out.x(t, p);
          out.y(g, p) = (1 - u) * out.y(last_valid, p) + u * out.y(t, p);
          ++out.points_filled;
        }
      }
      last_valid = t;
    }
  }
  out.usable.assign(static_cast<std::size_t>(frames), false);
  for (int t = 0; t < frames; ++t) {
    int present = 0;
    for (int p = 0; p < points; ++p) present += std::isfinite(out.x(t, p)) ? 1 : 0;
    const bool ends = std::isfinite(out.x(t, 0)) && std::isfinite(out.x(t, points - 1));
    out.usable[static_cast<std::size_t>(t)] = ends && present >= 4;
    out.frames_used += out.usable[static_cast<std::size_t>(t)] ? 1 : 0;
  }
  return out;
}

}  // namespace undulate::kinematics
