#include "undulate/kinematics/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>

#include "undulate/core/error.hpp"
#include "undulate/io/results.hpp"
#include "undulate/kinematics/clean.hpp"
#include "undulate/kinematics/spectral.hpp"

namespace undulate::kinematics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<int> midline_columns(const io::TrackSet& tracks, const TrialConfig& config,
                                 std::vector<std::string>& names) {
  names = config.midline.empty() ? tracks.point_names : config.midline;
  std::vector<int> columns;
  for (const auto& name : names) columns.push_back(tracks.point(name));
  const auto landmark = [&](const std::string& name, std::size_t fallback) {
    if (name.empty()) return fallback;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      throw InputError(tracks.source + ": landmark '" + name + "' is not one of the midline parts");
    }
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t first = landmark(config.s0, 0);
  const std::size_t last = landmark(config.s1, names.size() - 1);
  if (last <= first) {
    throw InputError(tracks.source + ": landmark s1 '" + names[last] + "' must come after s0 '" +
                     names[first] + "' on the midline");
  }
  names = std::vector<std::string>(names.begin() + static_cast<long>(first),
                                   names.begin() + static_cast<long>(last) + 1);
  columns = std::vector<int>(columns.begin() + static_cast<long>(first),
                             columns.begin() + static_cast<long>(last) + 1);
  if (columns.size() < 4) {
    throw InputError(tracks.source +
                     ": the midline needs at least 4 body parts between s0 and s1, got " +
                     std::to_string(columns.size()));
  }
  return columns;
}

// Linear interpolation of the shape across unusable frames (held constant beyond the ends).
void fill_unusable(Eigen::Matrix2Xd& w, const std::vector<bool>& usable) {
  const auto n = static_cast<int>(w.cols());
  int previous = -1;
  for (int t = 0; t < n; ++t) {
    if (!usable[static_cast<std::size_t>(t)]) continue;
    for (int g = previous + 1; g < t; ++g) {
      const double u = previous < 0 ? 1.0 : static_cast<double>(g - previous) / (t - previous);
      w.col(g) =
          previous < 0 ? w.col(t) : Eigen::Vector2d((1 - u) * w.col(previous) + u * w.col(t));
    }
    previous = t;
  }
  for (int g = previous + 1; g < n; ++g) w.col(g) = w.col(previous);
}

Eigen::VectorXd uniform_grid(int samples) {
  return Eigen::VectorXd::LinSpaced(samples, 0.0, 1.0);
}

void require_usable_frames(const TrialAnalysis& a) {
  if (a.frames_used < 8) {
    throw InputError(a.source + ": only " + std::to_string(a.frames_used) + " usable frames (of " +
                     std::to_string(a.frames_total) + "); at least 8 are needed");
  }
}

constexpr double kLowR2 = 0.3;

int longest_run(const std::vector<bool>& usable) {
  int best = 0, run = 0;
  for (bool u : usable) {
    run = u ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

std::string fixed(double v, int digits = 3) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

// Warnings that say when a result is not to be trusted (issue #13), each with its evidence,
// and the verdict they give.
void add_quality_warnings(TrialAnalysis& a, const TrialConfig& config) {
  const double range = config.wave.xi_max - config.wave.xi_min;
  const double margin = std::max(0.01 * range, 1e-3);
  if (a.xi - config.wave.xi_min <= margin || config.wave.xi_max - a.xi <= margin) {
    const bool low = a.xi - config.wave.xi_min <= margin;
    a.warnings.push_back("xi = " + fixed(a.xi) + " is at the " + (low ? "lower" : "upper") +
                         " end of its search range [" + fixed(config.wave.xi_min) + ", " +
                         fixed(config.wave.xi_max) +
                         "] (analysis.xi_min/xi_max): no interior optimum, so xi, the shape and "
                         "sigma are not determined by the data");
  }
  a.longest_usable_run = longest_run(a.usable);
  if (a.loop.frequency > 0) {
    const double per_cycle = 1.0 / a.loop.frequency;
    if (a.longest_usable_run < per_cycle) {
      a.warnings.push_back(
          "too few contiguous frames per cycle: the longest run of usable frames "
          "is " +
          std::to_string(a.longest_usable_run) + " for a cycle of " + fixed(per_cycle) +
          " frames, so no whole cycle is observed without gaps");
    } else if (per_cycle < 6.0) {
      a.warnings.push_back("only " + fixed(per_cycle) +
                           " frames per body-wave cycle: the wave is undersampled in time");
    }
  }
  if (std::isfinite(a.tail_frequency_hz) && a.tail_frequency_hz > 0 && a.frequency_hz > 0) {
    const double ratio = a.frequency_hz / a.tail_frequency_hz;
    if (ratio > 1.5 || ratio < 1.0 / 1.5) {
      a.warnings.push_back(
          "frequency estimates disagree: the body wave gives " + fixed(a.frequency_hz) +
          " Hz, the lateral excursion of the last marker (" +
          (a.midline_points.empty() ? std::string("tail") : a.midline_points.back()) + ") " +
          fixed(a.tail_frequency_hz) + " Hz");
    }
  }
  // Per-frame curvature is noisy (a 1 % marker noise already gives R^2 ~ 0.45 on an exact
  // two-mode wave), so only an R^2 below that of such noise is a warning.
  if (a.r2_projection < kLowR2) {
    a.warnings.push_back("low R^2: the two-mode wave captures " + fixed(a.r2_projection, 2) +
                         " of the curvature's variance (< " + fixed(kLowR2, 2) + ")");
  }
  const std::size_t count = a.warnings.size();
  a.quality = count == 0 ? "good" : count == 1 ? "questionable" : "unreliable";
}

// Results that must be finite; a NaN or infinity here means the computation failed.
void require_finite_results(const TrialAnalysis& a) {
  const auto check = [&](double v, const std::string& what) {
    io::require_finite(v, a.source + ": " + what);
  };
  check(a.xi, "xi");
  check(a.xi_curvature, "xi_curvature_criterion");
  check(a.loop.sigma, "sigma");
  check(a.frequency_hz, "frequency_hz");
  check(a.r2_projection, "r2_projection");
  check(a.r2_ellipse, "r2_ellipse");
  if (!a.shape.allFinite()) check(a.shape.sum(), "the shape (w1, w2)");
}

// The wave steps shared by both inputs, from κ, w and the usable flags.
void finish_wave(TrialAnalysis& a, const TrialConfig& config) {
  require_usable_frames(a);
  fill_unusable(a.shape, a.usable);
  a.loop = analyse_loop(a.shape, a.usable, config.loop);
  a.frequency_hz = a.loop.frequency * a.fps;
  a.wavelength = 1.0 / a.xi;
  // Each frame's projection depends on its own κ only: those of unusable frames (not finite) are
  // set to zero, without a copy of κ.
  Eigen::Matrix2Xd projected = project_curvature(a.curvature, a.s_grid, a.xi);
  for (Eigen::Index t = 0; t < projected.cols(); ++t) {
    if (!a.usable[static_cast<std::size_t>(t)]) projected.col(t).setZero();
  }
  a.curvature_projection = reconstruct_curvature(projected, a.s_grid, a.xi);
  a.curvature_ellipse = reconstruct_curvature(a.loop.ellipse_trajectory, a.s_grid, a.xi);
  a.r2_projection = r_squared(a.curvature, a.curvature_projection, a.usable);
  a.r2_ellipse = r_squared(a.curvature, a.curvature_ellipse, a.usable);
  require_finite_results(a);
  if (a.loop.frequency * a.frames_total < 1.5) {
    a.warnings.push_back(
        "fewer than 1.5 body-wave cycles in the trial: frequency, flatness and "
        "direction are unreliable");
  }
  add_quality_warnings(a, config);
}

// Dominant frequency (Hz) of the last marker's lateral excursion: its signed distance from the
// line through the head and the centroid of the midline markers, interpolated over gaps.
double tail_frequency(const std::vector<FramePoints>& frames, const std::vector<int>& frame,
                      int frames_total, double fps) {
  if (frames.size() < 8) return std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd lateral = Eigen::VectorXd::Constant(frames_total, kNaN);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Matrix2Xd& p = frames[i].points;
    const Eigen::Vector2d centre = p.rowwise().mean();
    const Eigen::Vector2d axis = p.col(0) - centre;
    if (!(axis.norm() > 0)) continue;
    const Eigen::Vector2d u = axis.normalized();
    const Eigen::Vector2d d = p.col(p.cols() - 1) - centre;
    lateral(frame[i]) = u.x() * d.y() - u.y() * d.x();
  }
  int first = 0, last = frames_total - 1;
  while (first < frames_total && std::isnan(lateral(first))) ++first;
  while (last > first && std::isnan(lateral(last))) --last;
  if (last - first < 8) return std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd signal = lateral.segment(first, last - first + 1);
  for (int t = 0, previous = -1; t < signal.size(); ++t) {
    if (std::isnan(signal(t))) continue;
    for (int g = previous + 1; g < t; ++g) {
      signal(g) =
          signal(previous) + (signal(t) - signal(previous)) * (g - previous) / (t - previous);
    }
    previous = t;
  }
  return dominant_frequency(signal) * fps;
}

}  // namespace

TrialAnalysis analyze_tracks(const io::TrackSet& tracks, const TrialConfig& config,
                             const FitProgress& progress) {
  if (!(config.fps > 0.0)) {
    throw InputError(tracks.source + ": frame rate: not given or zero (set tracks.fps)");
  }
  TrialAnalysis a;
  a.source = tracks.source;
  a.format = tracks.format;
  a.fps = config.fps;
  const std::vector<int> columns = midline_columns(tracks, config, a.midline_points);
  check_track_coordinates(tracks, columns, config.pcutoff);
  // Outliers are judged against the raw midline's median length, the glitches' own frames aside.
  const CleanTracks clean = clean_tracks(
      tracks, columns, config.pcutoff, config.max_gap, config.y_down,
      outlier_rejection(config, median_polyline_length(tracks, columns, config.pcutoff)));
  a.frames_total = tracks.frame_count();
  a.frames_used = clean.frames_used;
  a.points_dropped = clean.points_dropped;
  a.points_rejected = clean.points_rejected;
  a.points_filled = clean.points_filled;
  a.usable = clean.usable;
  a.frames = tracks.frames;
  a.time.resize(a.frames_total);
  for (int t = 0; t < a.frames_total; ++t) {
    a.time(t) = static_cast<double>(tracks.frames[static_cast<std::size_t>(t)] - tracks.frames[0]) /
                config.fps;
  }
  a.s_grid = uniform_grid(config.samples);
  a.curvature = Eigen::MatrixXd::Constant(a.frames_total, config.samples, kNaN);
  a.shape = Eigen::Matrix2Xd::Zero(2, a.frames_total);
  a.centre_of_mass = Eigen::Matrix2Xd::Constant(2, a.frames_total, kNaN);

  // Markers sit at fixed places on the body: their arc positions are the per-point medians of the
  // normalised cumulative chord length over complete frames, far less noisy than any one frame's.
  const auto n_points = static_cast<Eigen::Index>(columns.size());
  Eigen::VectorXd nominal_s = Eigen::VectorXd::LinSpaced(n_points, 0.0, 1.0);
  {
    std::vector<std::vector<double>> positions(static_cast<std::size_t>(n_points));
    for (int t = 0; t < a.frames_total; ++t) {
      if (!clean.x.row(t).allFinite()) continue;
      Eigen::Matrix2Xd points(2, n_points);
      for (Eigen::Index p = 0; p < n_points; ++p)
        points.col(p) = Eigen::Vector2d(clean.x(t, p), clean.y(t, p));
      const Midline m = make_midline(points);
      if (!(std::isfinite(m.chord_length) && m.chord_length > 0)) continue;
      for (Eigen::Index p = 0; p < n_points; ++p)
        positions[static_cast<std::size_t>(p)].push_back(m.s(p));
    }
    if (positions[0].size() >= 3) {
      for (Eigen::Index p = 1; p + 1 < n_points; ++p) {
        auto& v = positions[static_cast<std::size_t>(p)];
        std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
        nominal_s(p) = v[v.size() / 2];
      }
    }
  }
  // Each usable frame's midline, κ, centre and heading (frames in parallel), then gathered in
  // frame order.
  std::vector<int> candidates;
  for (int t = 0; t < a.frames_total; ++t) {
    if (a.usable[static_cast<std::size_t>(t)]) candidates.push_back(t);
  }
  struct FrameResult {
    bool ok = false;
    double length = 0.0;
    Eigen::Vector2d centre;
    Eigen::Vector2d heading;
    FramePoints frame;
  };
  std::vector<FrameResult> results(candidates.size());
  const auto n_candidates = static_cast<int>(candidates.size());
  int failed_frame = std::numeric_limits<int>::max();
  std::string failure;
#pragma omp parallel for schedule(dynamic, 64)
  for (int i = 0; i < n_candidates; ++i) {
    const int t = candidates[static_cast<std::size_t>(i)];
    FrameResult& out = results[static_cast<std::size_t>(i)];
    Eigen::Matrix2Xd points(2, n_points);
    Eigen::VectorXd s(n_points);
    int count = 0;
    for (Eigen::Index p = 0; p < n_points; ++p) {
      if (!std::isfinite(clean.x(t, p))) continue;
      s(count) = nominal_s(p);
      points.col(count++) = Eigen::Vector2d(clean.x(t, p), clean.y(t, p));
    }
    Midline m = make_midline(points.leftCols(count));
    m.s = s.head(count);
    // A frame of no length, or one whose points are so far apart that its length overflows.
    if (!(std::isfinite(m.chord_length) && m.chord_length > 0.0)) continue;
    out.ok = true;
    try {
      a.curvature.row(t) =
          midline_curvature(m, a.s_grid, config.curvature, &out.length).transpose();
    } catch (const std::exception& error) {  // not to leave the parallel loop
#pragma omp critical(undulate_frame_failure)
      if (t < failed_frame) {
        failed_frame = t;
        failure = error.what();
      }
      continue;
    }
    // Centre of mass of the polyline (uniform line density).
    out.centre = Eigen::Vector2d::Zero();
    for (Eigen::Index c = 0; c + 1 < m.points.cols(); ++c) {
      out.centre += 0.5 * (m.points.col(c) + m.points.col(c + 1)) * (m.s(c + 1) - m.s(c));
    }
    out.heading = (m.points.col(0) - m.points.col(m.points.cols() - 1)).normalized();
    out.frame = {m.points, m.s, chord_angles(m)};
  }
  if (failed_frame != std::numeric_limits<int>::max()) {
    throw ComputationError(tracks.source + ": frame " +
                           std::to_string(tracks.frames[static_cast<std::size_t>(failed_frame)]) +
                           ": curvature: " + failure);
  }
  std::vector<int> chord_frame;
  std::vector<FramePoints> point_frames;
  std::vector<double> lengths;
  Eigen::Vector2d heading_sum = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const int t = candidates[i];
    FrameResult& r = results[i];
    if (!r.ok) {
      a.usable[static_cast<std::size_t>(t)] = false;
      --a.frames_used;
      continue;
    }
    lengths.push_back(r.length);
    a.centre_of_mass.col(t) = r.centre;
    heading_sum += r.heading;
    chord_frame.push_back(t);
    point_frames.push_back(std::move(r.frame));
  }
  require_usable_frames(a);
  a.tail_frequency_hz = tail_frequency(point_frames, chord_frame, a.frames_total, config.fps);
  // ξ and w per frame from the marker positions (maximum likelihood for position noise), each
  // fit started from the chord-angle least squares.
  if (progress.start) {
    progress.start(xi_search_frame_fits(point_frames.size(), config.wave) + point_frames.size());
  }
  a.xi = fit_xi_to_points(point_frames, config.wave, progress.advance);
  const Eigen::Matrix2Xd shapes = fit_frame_shapes(point_frames, a.xi, progress.advance);
  for (std::size_t i = 0; i < chord_frame.size(); ++i) {
    a.shape.col(chord_frame[i]) = shapes.col(static_cast<Eigen::Index>(i));
  }
  Eigen::MatrixXd usable_kappa(a.frames_used, config.samples);
  for (int t = 0, row = 0; t < a.frames_total; ++t) {
    if (a.usable[static_cast<std::size_t>(t)]) usable_kappa.row(row++) = a.curvature.row(t);
  }
  a.xi_curvature = fit_xi_to_curvature(usable_kappa, a.s_grid, config.wave);
  finish_wave(a, config);

  std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2),
                   lengths.end());
  a.body_length = lengths[lengths.size() / 2];
  const int first = chord_frame.front();
  const int last = chord_frame.back();
  const double duration = a.time(last) - a.time(first);
  if (duration > 0.0) {
    const Eigen::Vector2d heading = heading_sum.normalized();
    const double forward = (a.centre_of_mass.col(last) - a.centre_of_mass.col(first)).dot(heading);
    a.speed_bl_per_s = forward / a.body_length / duration;
    if (a.frequency_hz > 0) a.speed_bl_per_cycle = a.speed_bl_per_s / a.frequency_hz;
  }
  return a;
}

TrialAnalysis analyze_curvature(const Eigen::MatrixXd& kappa, const TrialConfig& config,
                                const std::string& source) {
  if (!(config.fps > 0.0)) {
    throw InputError(source + ": frame rate: not given or zero (set tracks.fps)");
  }
  TrialAnalysis a;
  a.source = source;
  a.format = "curvature-matrix";
  a.fps = config.fps;
  a.frames_total = static_cast<int>(kappa.rows());
  a.s_grid = uniform_grid(static_cast<int>(kappa.cols()));
  a.curvature = kappa;
  a.usable.assign(static_cast<std::size_t>(a.frames_total), false);
  for (int t = 0; t < a.frames_total; ++t) {
    a.frames.push_back(t);
    a.usable[static_cast<std::size_t>(t)] = kappa.row(t).allFinite();
    a.frames_used += a.usable[static_cast<std::size_t>(t)] ? 1 : 0;
  }
  a.time = Eigen::VectorXd::LinSpaced(a.frames_total, 0.0, (a.frames_total - 1) / config.fps);
  require_usable_frames(a);
  Eigen::MatrixXd usable_kappa(a.frames_used, kappa.cols());
  for (int t = 0, row = 0; t < a.frames_total; ++t) {
    if (a.usable[static_cast<std::size_t>(t)]) usable_kappa.row(row++) = kappa.row(t);
  }
  a.xi = a.xi_curvature = fit_xi_to_curvature(usable_kappa, a.s_grid, config.wave);
  a.shape = Eigen::Matrix2Xd::Zero(2, a.frames_total);
  const Eigen::Matrix2Xd w = project_curvature(usable_kappa, a.s_grid, a.xi);
  for (int t = 0, row = 0; t < a.frames_total; ++t) {
    if (a.usable[static_cast<std::size_t>(t)]) a.shape.col(t) = w.col(row++);
  }
  a.centre_of_mass = Eigen::Matrix2Xd::Constant(2, a.frames_total, kNaN);
  finish_wave(a, config);
  return a;
}

nlohmann::json analysis_summary(const TrialAnalysis& a) {
  const LoopShape& l = a.loop;
  auto value = [](double v, const char* unit) {
    return nlohmann::json{{"value", v}, {"unit", unit}};
  };
  nlohmann::json j = {
      {"source", a.source},
      {"format", a.format},
      {"midline_points", a.midline_points},
      {"frames_total", a.frames_total},
      {"frames_used", a.frames_used},
      {"points_dropped", a.points_dropped},
      {"points_rejected", a.points_rejected},
      {"points_filled", a.points_filled},
      {"xi", value(a.xi, "1/BL")},
      {"xi_curvature_criterion", value(a.xi_curvature, "1/BL")},
      {"wavelength", value(a.wavelength, "BL")},
      {"sigma", value(l.sigma, "1")},
      {"sigma_variance_ratio", value(l.sigma_variance_ratio, "1")},
      {"sigma_raw", value(l.sigma_raw, "1")},
      {"sigma_ellipse", value(l.sigma_ellipse, "1")},
      {"ellipse_orientation", value(l.ellipse_orientation_deg, "deg")},
      {"ellipse_major", value(l.ellipse_major, "1/BL")},
      {"ellipse_minor", value(l.ellipse_minor, "1/BL")},
      {"direction", l.head_to_tail ? "head_to_tail" : "tail_to_head"},
      {"frequency_hz", value(a.frequency_hz, "Hz")},
      {"r2_projection", value(a.r2_projection, "1")},
      {"r2_ellipse", value(a.r2_ellipse, "1")},
      {"body_length", value(a.body_length, "input units")},
      {"speed_bl_per_s", value(a.speed_bl_per_s, "BL/s")},
      {"speed_bl_per_cycle", value(a.speed_bl_per_cycle, "BL/cycle")},
      {"noise_covariance_w",
       {{"value", {l.noise_covariance(0, 0), l.noise_covariance(0, 1), l.noise_covariance(1, 1)}},
        {"unit", "1/BL^2 (w1w1, w1w2, w2w2)"}}},
      {"tail_frequency_hz", value(a.tail_frequency_hz, "Hz")},
      {"longest_usable_run", a.longest_usable_run},
      {"warnings", a.warnings},
      {"quality", a.quality},
      {"definitions",
       {{"sigma",
         "sqrt(l2/l1) of the PCA of (w1,w2) after low-pass filtering and subtracting the "
         "measurement-noise covariance; sigma_variance_ratio = l2/l1 (the paper's literal "
         "ratio, = sigma^2)"},
        {"xi",
         "minimises the summed squared marker-position residual of the curvature-basis body "
         "(the maximum-likelihood form of the projection criterion); "
         "xi_curvature_criterion is the literal ||kappa - B'(BB')^-1 B kappa|| on measured kappa"},
        {"direction", "clockwise (w1, w2) loops are head-to-tail travelling waves"}}},
  };
  return j;
}

}  // namespace undulate::kinematics
