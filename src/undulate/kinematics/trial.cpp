#include "undulate/kinematics/trial.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "undulate/core/error.hpp"

namespace undulate::kinematics {

io::ConfigDocument open_trial_document(const std::string& path,
                                       const std::vector<std::string>& overrides) {
  io::ConfigDocument document = path.empty() ? io::ConfigDocument::parse("", "trial defaults")
                                             : io::ConfigDocument::from_file(path);
  for (const auto& assignment : overrides) document.set(assignment);
  return document;
}

TrialConfig read_trial_config(io::ConfigDocument& document) {
  using io::Bounds;
  TrialConfig c;
  const io::ConfigTable root = io::ConfigTable::root(document);

  const io::ConfigTable body = root.table("body");
  c.midline = body.strings("midline", {});
  c.s0 = body.string("s0", "", {});
  c.s1 = body.string("s1", "", {});
  for (const char* key : {"midline", "s0", "s1"})
    c.origin[std::string("body.") + key] = body.where(key);
  body.finish();

  const io::ConfigTable feet = root.table("feet");
  c.feet = {feet.string("fore_left", "", {}), feet.string("fore_right", "", {}),
            feet.string("hind_left", "", {}), feet.string("hind_right", "", {})};
  for (const char* key : {"fore_left", "fore_right", "hind_left", "hind_right"}) {
    c.origin[std::string("feet.") + key] = feet.where(key);
  }
  feet.finish();

  const io::ConfigTable tracks = root.table("tracks");
  c.pcutoff = tracks.number("pcutoff", c.pcutoff, Bounds::closed(0.0, 1.0));
  c.fps = tracks.number("fps", c.fps, Bounds::non_negative());
  c.units = tracks.string("units", c.units, {});
  c.scale = tracks.number("scale", c.scale, Bounds::positive());
  c.y_down = tracks.boolean("y_down", c.y_down);
  c.max_gap = tracks.integer("max_gap", c.max_gap, 0, 1000000);
  c.outlier_window = tracks.integer("outlier_window", c.outlier_window, 0, kMaxOutlierWindow);
  if (!valid_outlier_window(c.outlier_window)) {
    tracks.fail("outlier_window", "must be 0 (no rejection) or odd and at least 3, got " +
                                      std::to_string(c.outlier_window));
  }
  c.outlier_distance = tracks.number("outlier_distance", c.outlier_distance,
                                     Bounds{0.0, kMaxOutlierDistance, true, false});
  c.reading.individual = tracks.string("individual", "", {});
  c.reading.plane = tracks.string("plane", "xy", {"xy", "xz", "yz"});
  c.reading.columns.frame = tracks.string("frame_column", "frame", {});
  c.reading.columns.point = tracks.string("point_column", "point", {});
  c.reading.columns.x = tracks.string("x_column", "x", {});
  c.reading.columns.y = tracks.string("y_column", "y", {});
  c.reading.columns.likelihood = tracks.string("likelihood_column", "likelihood", {});
  tracks.finish();

  const io::ConfigTable analysis = root.table("analysis");
  c.samples = analysis.integer("samples", c.samples, 5, 1001);  // frames × samples are written
  c.curvature.estimator = parse_curvature_estimator(
      analysis.string("curvature", "spline", {"spline", "blurred-segment"}));
  c.curvature.spline_smoothing =
      analysis.number("spline_smoothing", c.curvature.spline_smoothing, Bounds::positive());
  c.curvature.segment_width =
      analysis.number("segment_width", c.curvature.segment_width, Bounds::positive());
  c.wave.xi_min = analysis.number("xi_min", c.wave.xi_min, {0.0, kMaxXi, true, false});
  c.wave.xi_max = analysis.number("xi_max", c.wave.xi_max, {0.0, kMaxXi, true, false});
  if (c.wave.xi_max <= c.wave.xi_min) analysis.fail("xi_max", "must be > xi_min");
  c.loop.lowpass_harmonics =
      analysis.number("lowpass_harmonics", c.loop.lowpass_harmonics, {0.0, 1000.0, true, false});
  c.loop.noise_correction = analysis.boolean("noise_correction", c.loop.noise_correction);
  analysis.finish();

  const io::ConfigTable coordination = root.table("coordination");
  c.coordination.stance_speed =
      coordination.number("stance_speed", c.coordination.stance_speed, Bounds::non_negative());
  c.coordination.hysteresis =
      coordination.number("hysteresis", c.coordination.hysteresis, Bounds::at_least(1.0));
  c.coordination.min_phase_frames =
      coordination.integer("min_phase_frames", c.coordination.min_phase_frames, 0, 100000);
  c.coordination.speed_window =
      coordination.integer("speed_window", c.coordination.speed_window, 0, 1001);
  coordination.finish();
  root.finish();
  return c;
}

}  // namespace undulate::kinematics

namespace undulate::kinematics {

void check_track_coordinates(const io::TrackSet& tracks, const std::vector<int>& columns,
                             double pcutoff) {
  for (int t = 0; t < tracks.frame_count(); ++t) {
    for (const int p : columns) {
      if (!(tracks.likelihood(t, p) >= pcutoff)) continue;
      for (const auto& [axis, value] : {std::pair{"x", tracks.x(t, p)}, {"y", tracks.y(t, p)}}) {
        if (!(std::abs(value) > kMaxCoordinate) || std::isinf(value)) continue;
        std::ostringstream message;
        message << tracks.source << ": frame " << tracks.frames[static_cast<std::size_t>(t)] << ": "
                << tracks.point_names[static_cast<std::size_t>(p)] << "." << axis << " = " << value
                << " is beyond +-" << kMaxCoordinate << ", the largest coordinate analysed";
        throw InputError(message.str());
      }
    }
  }
}

OutlierRejection outlier_rejection(const TrialConfig& config, double body_length) {
  const double distance = config.outlier_distance * body_length;
  if (config.outlier_window == 0 || !(body_length > 0.0) || !std::isfinite(distance)) return {};
  return {config.outlier_window, distance};
}

void check_track_names(const io::TrackSet& tracks, const TrialConfig& config) {
  const auto check = [&](const std::string& key, const std::string& name) {
    if (name.empty() || std::find(tracks.point_names.begin(), tracks.point_names.end(), name) !=
                            tracks.point_names.end()) {
      return;
    }
    std::string known;
    for (const auto& n : tracks.point_names) known += (known.empty() ? "" : ", ") + n;
    const auto it = config.origin.find(key);
    const std::string where = it != config.origin.end() ? it->second : key;
    throw InputError(where + ": no body part '" + name + "' in " + tracks.source +
                     " (the file has: " + known + ")");
  };
  for (const auto& name : config.midline) check("body.midline", name);
  check("body.s0", config.s0);
  check("body.s1", config.s1);
  check("feet.fore_left", config.feet.fore_left);
  check("feet.fore_right", config.feet.fore_right);
  check("feet.hind_left", config.feet.hind_left);
  check("feet.hind_right", config.feet.hind_right);
}

}  // namespace undulate::kinematics
