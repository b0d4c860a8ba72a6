#include "undulate/kinematics/clean.hpp"

#include <cmath>
#include <limits>

namespace undulate::kinematics {

CleanTracks clean_tracks(const io::TrackSet& tracks, const std::vector<int>& columns,
                         double pcutoff, int max_gap, bool y_down) {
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
