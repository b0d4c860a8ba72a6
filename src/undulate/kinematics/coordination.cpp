#include "undulate/kinematics/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "undulate/core/error.hpp"
#include "undulate/kinematics/clean.hpp"
#include "undulate/kinematics/wave.hpp"

namespace undulate::kinematics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
const std::array<const char*, 4> kLimbNames = {"FL", "FR", "HL", "HR"};

double wrap_fraction(double x) {
  return x - std::floor(x);
}

// Centred moving average, ignoring NaN.
Eigen::Matrix2Xd smooth_positions(const Eigen::Matrix2Xd& p, int window) {
  const auto n = p.cols();
  const int half = std::max(window, 1) / 2;
  Eigen::Matrix2Xd out = Eigen::Matrix2Xd::Constant(2, n, std::nan(""));
  for (Eigen::Index t = 0; t < n; ++t) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (Eigen::Index k = std::max<Eigen::Index>(0, t - half);
         k <= std::min<Eigen::Index>(n - 1, t + half); ++k) {
      if (p.col(k).allFinite()) {
        sum += p.col(k);
        ++count;
      }
    }
    if (count > 0 && p.col(t).allFinite()) out.col(t) = sum / count;
  }
  return out;
}

std::vector<bool> detect_stance(const Eigen::VectorXd& speed, double threshold, double hysteresis,
                                int min_frames) {
  const auto n = static_cast<int>(speed.size());
  std::vector<bool> stance(static_cast<std::size_t>(n), false);
  // Frames before the first measured speed take its state (no footfall is invented there).
  int first = 0;
  while (first < n && !std::isfinite(speed(first))) ++first;
  bool state = first < n && speed(first) < threshold;
  for (int t = 0; t < n; ++t) {
    if (std::isfinite(speed(t))) {
      if (state && speed(t) > threshold * hysteresis)
        state = false;
      else if (!state && speed(t) < threshold)
        state = true;
    }
    stance[static_cast<std::size_t>(t)] = state;
  }
  // Merge interior runs shorter than min_frames into their neighbours, shortest first.
  while (true) {
    int best_start = -1, best_length = min_frames;
    int start = 0;
    for (int t = 1; t <= n; ++t) {
      if (t < n && stance[static_cast<std::size_t>(t)] == stance[static_cast<std::size_t>(start)])
        continue;
      if (start > 0 && t < n && t - start < best_length) {
        best_length = t - start;
        best_start = start;
      }
      start = t;
    }
    if (best_start < 0) break;
    for (int k = best_start; k < best_start + best_length; ++k) {
      stance[static_cast<std::size_t>(k)] = !stance[static_cast<std::size_t>(k)];
    }
  }
  return stance;
}

// Circular mean of fractions of a cycle, and circular s.d. in the same units.
std::pair<double, double> circular_fraction(const std::vector<double>& fractions) {
  std::vector<double> angles;
  for (double f : fractions) angles.push_back(kTwoPi * f);
  const CircularSummary c = circular_summary(angles);
  return {wrap_fraction(c.mean / kTwoPi), c.standard_deviation / kTwoPi};
}

// Limb phase of fore after hind on one side, for each stride of the hind foot.
std::vector<double> side_limb_phases(const LimbCoordination& hind, const LimbCoordination& fore) {
  std::vector<double> phases;
  for (std::size_t k = 0; k + 1 < hind.footfalls.size(); ++k) {
    const int a = hind.footfalls[k], b = hind.footfalls[k + 1];
    for (int f : fore.footfalls) {
      if (f >= a && f < b) {
        phases.push_back(static_cast<double>(f - a) / (b - a));
        break;
      }
    }
  }
  return phases;
}

std::string stride_sequence(const Coordination& c, int start, int end) {
  std::vector<std::pair<int, std::string>> events;
  for (std::size_t l = 0; l < 4; ++l) {
    if (!c.limbs[l].present) continue;
    for (int f : c.limbs[l].footfalls) {
      if (f >= start && f < end) {
        events.emplace_back(f, kLimbNames[l]);
        break;
      }
    }
  }
  std::stable_sort(events.begin(), events.end());
  std::string sequence;
  for (const auto& [frame, name] : events) sequence += (sequence.empty() ? "" : "-") + name;
  return sequence;
}

double loop_flatness(const Eigen::Matrix2Xd& w, double* amplitude) {
  const Eigen::Vector2d mean = w.rowwise().mean();
  const Eigen::Matrix2Xd d = w.colwise() - mean;
  Eigen::Vector2d v;
  const double sigma = pca_flatness(d * d.transpose() / std::max<Eigen::Index>(w.cols(), 1), &v);
  *amplitude = std::sqrt(2.0 * v(1));
  return sigma;
}

}  // namespace

std::string hildebrand_class(double limb_phase) {
  static const std::array<const char*, 8> names = {"pace",
                                                   "lateral-sequence lateral couplets",
                                                   "lateral-sequence singlefoot",
                                                   "lateral-sequence diagonal couplets",
                                                   "trot",
                                                   "diagonal-sequence diagonal couplets",
                                                   "diagonal-sequence singlefoot",
                                                   "diagonal-sequence lateral couplets"};
  const double f = wrap_fraction(limb_phase + 1.0 / 16.0);
  return names[static_cast<std::size_t>(std::min(7.0, std::floor(f * 8.0)))];
}

Coordination analyze_coordination(const io::TrackSet& tracks, const TrialConfig& config,
                                  const TrialAnalysis& wave, const CoordinationOptions& options) {
  Coordination c;
  const std::array<std::string, 4> names = {config.feet.fore_left, config.feet.fore_right,
                                            config.feet.hind_left, config.feet.hind_right};
  const int s0 = tracks.point(wave.midline_points.front());
  const int s1 = tracks.point(wave.midline_points.back());
  const int next_to_s0 = tracks.point(wave.midline_points[1]);
  const int next_to_s1 = tracks.point(wave.midline_points[wave.midline_points.size() - 2]);
  std::vector<int> columns = {s0, next_to_s0, next_to_s1, s1};
  std::array<int, 4> foot_column{-1, -1, -1, -1};
  for (std::size_t l = 0; l < 4; ++l) {
    if (names[l].empty()) continue;
    foot_column[l] = static_cast<int>(columns.size());
    columns.push_back(tracks.point(names[l]));
  }
  check_track_coordinates(tracks, columns, config.pcutoff);
  const double length = wave.body_length;
  const CleanTracks clean = clean_tracks(tracks, columns, config.pcutoff, config.max_gap,
                                         config.y_down, outlier_rejection(config, length));
  const int n = tracks.frame_count();
  c.stance_speed =
      options.stance_speed > 0 ? options.stance_speed : 0.3 * std::abs(wave.speed_bl_per_s);
  if (!(c.stance_speed > 0)) {
    throw InputError(tracks.source +
                     ": coordination: the body does not advance; set a stance speed");
  }

  // Girdle convexity: κ at s = 0 and s = 1 from the fitted shape (science.md §2.3, κ_g = B_g·w).
  const double omega = kTwoPi * wave.xi;
  Eigen::VectorXd kappa_fore(n), kappa_hind(n);
  for (int t = 0; t < n; ++t) {
    kappa_fore(t) = wave.shape(1, t);
    kappa_hind(t) = wave.shape(0, t) * std::sin(omega) + wave.shape(1, t) * std::cos(omega);
  }
  c.fore_girdle_phase = instantaneous_phase(kappa_fore);
  c.hind_girdle_phase = instantaneous_phase(kappa_hind);
  c.w1_phase = instantaneous_phase(wave.shape.row(0).transpose());
  c.w2_phase = instantaneous_phase(wave.shape.row(1).transpose());

  std::vector<double> all_duty;
  for (std::size_t l = 0; l < 4; ++l) {
    LimbCoordination& limb = c.limbs[l];
    limb.name = names[l].empty() ? kLimbNames[l] : names[l];
    if (foot_column[l] < 0) continue;
    limb.present = true;
    const bool fore = l < 2;
    const double side = l % 2 == 0 ? 1.0 : -1.0;
    Eigen::Matrix2Xd foot(2, n);
    limb.excursion = Eigen::VectorXd::Constant(n, std::nan(""));
    for (int t = 0; t < n; ++t) {
      foot.col(t) = Eigen::Vector2d(clean.x(t, foot_column[l]), clean.y(t, foot_column[l]));
      const int g = fore ? 0 : 3, neighbour = fore ? 1 : 2;
      const Eigen::Vector2d girdle(clean.x(t, g), clean.y(t, g));
      const Eigen::Vector2d head_ward =
          fore ? Eigen::Vector2d(girdle -
                                 Eigen::Vector2d(clean.x(t, neighbour), clean.y(t, neighbour)))
               : Eigen::Vector2d(Eigen::Vector2d(clean.x(t, neighbour), clean.y(t, neighbour)) -
                                 girdle);
      if (foot.col(t).allFinite() && girdle.allFinite() && head_ward.allFinite() &&
          head_ward.norm() > 0) {
        limb.excursion(t) = (foot.col(t) - girdle).dot(head_ward.normalized()) / length;
      }
    }
    const int cycle_frames =
        static_cast<int>(std::lround(1.0 / std::max(wave.loop.frequency, 1e-6)));
    const int window =
        options.speed_window > 0 ? options.speed_window : std::max(3, (cycle_frames / 10) | 1);
    const Eigen::Matrix2Xd smooth = smooth_positions(foot, window);
    const int h = 1;
    Eigen::VectorXd speed = Eigen::VectorXd::Constant(n, std::nan(""));
    for (int t = h; t + h < n; ++t) {
      speed(t) = (smooth.col(t + h) - smooth.col(t - h)).norm() / (2.0 * h) * wave.fps / length;
    }
    const int min_frames =
        options.min_phase_frames > 0
            ? options.min_phase_frames
            : std::max(2, static_cast<int>(std::lround(0.1 / std::max(wave.loop.frequency, 1e-6))));
    limb.stance = detect_stance(speed, c.stance_speed, options.hysteresis, min_frames);
    for (int t = 1; t < n; ++t) {
      if (limb.stance[static_cast<std::size_t>(t)] &&
          !limb.stance[static_cast<std::size_t>(t - 1)]) {
        limb.footfalls.push_back(t);
      }
    }
    for (std::size_t k = 0; k + 1 < limb.footfalls.size(); ++k) {
      int planted = 0;
      for (int t = limb.footfalls[k]; t < limb.footfalls[k + 1]; ++t)
        planted += limb.stance[static_cast<std::size_t>(t)];
      limb.stride_duty_factors.push_back(static_cast<double>(planted) /
                                         (limb.footfalls[k + 1] - limb.footfalls[k]));
    }
    if (!limb.stride_duty_factors.empty()) {
      double sum = 0.0;
      for (double d : limb.stride_duty_factors) sum += d;
      limb.duty_factor = sum / static_cast<double>(limb.stride_duty_factors.size());
      all_duty.insert(all_duty.end(), limb.stride_duty_factors.begin(),
                      limb.stride_duty_factors.end());
    }
    // Limb–body phase at each footfall: excursion phase minus the phase of side·κ_girdle.
    Eigen::VectorXd excursion = limb.excursion;
    for (int t = 0; t < n; ++t) {
      if (!std::isfinite(excursion(t))) excursion(t) = t > 0 ? excursion(t - 1) : 0.0;
    }
    const Eigen::VectorXd limb_phase = instantaneous_phase(excursion);
    const Eigen::VectorXd girdle_phase =
        instantaneous_phase(side * (fore ? kappa_fore : kappa_hind));
    std::vector<double> differences;
    for (int f : limb.footfalls)
      differences.push_back(std::remainder(limb_phase(f) - girdle_phase(f), kTwoPi));
    limb.body_phase = circular_summary(differences);
    const double m = std::abs(limb.body_phase.mean);
    limb.verdict = limb.body_phase.n < 3 || limb.body_phase.rayleigh_p >= 0.05 ? "not phase-locked"
                   : m < std::numbers::pi / 4                                  ? "in phase"
                   : m > 3 * std::numbers::pi / 4                              ? "anti-phase"
                                                                               : "shifted";
  }
  if (!all_duty.empty()) {
    double sum = 0.0;
    for (double d : all_duty) sum += d;
    c.duty_factor = sum / static_cast<double>(all_duty.size());
  }
  std::vector<double> phases = side_limb_phases(c.limbs[2], c.limbs[0]);
  const auto right = side_limb_phases(c.limbs[3], c.limbs[1]);
  phases.insert(phases.end(), right.begin(), right.end());
  if (!phases.empty()) {
    std::tie(c.limb_phase, c.limb_phase_sd) = circular_fraction(phases);
    c.hildebrand = hildebrand_class(c.limb_phase);
  }

  // Strides of the reference foot (hind left, else the first present foot).
  std::size_t reference = c.limbs[2].present ? 2 : 0;
  while (reference < 4 && !c.limbs[reference].present) ++reference;
  std::map<std::string, int> sequence_counts;
  if (reference < 4) {
    const auto& ff = c.limbs[reference].footfalls;
    for (std::size_t k = 0; k + 1 < ff.size(); ++k) {
      StrideRecord s;
      s.start_frame = ff[k];
      s.end_frame = ff[k + 1];
      s.duration_s = (s.end_frame - s.start_frame) / wave.fps;
      const Eigen::Vector2d a = wave.centre_of_mass.col(s.start_frame),
                            b = wave.centre_of_mass.col(s.end_frame);
      s.length_bl = a.allFinite() && b.allFinite() ? (b - a).norm() / length : std::nan("");
      for (std::size_t l = 0; l < 4; ++l) {
        s.duty_factors[l] = std::nan("");
        if (!c.limbs[l].present) continue;
        int planted = 0;
        for (int t = s.start_frame; t < s.end_frame; ++t)
          planted += c.limbs[l].stance[static_cast<std::size_t>(t)];
        s.duty_factors[l] = static_cast<double>(planted) / (s.end_frame - s.start_frame);
      }
      auto phase_in = [&](std::size_t hind, std::size_t fore) {
        if (!c.limbs[hind].present || !c.limbs[fore].present) return std::nan("");
        const auto& hf = c.limbs[hind].footfalls;
        const auto it = std::lower_bound(hf.begin(), hf.end(), s.start_frame);
        if (it == hf.end() || it + 1 == hf.end()) return std::nan("");
        for (int f : c.limbs[fore].footfalls) {
          if (f >= *it && f < *(it + 1)) return static_cast<double>(f - *it) / (*(it + 1) - *it);
        }
        return std::nan("");
      };
      s.limb_phase_left = phase_in(2, 0);
      s.limb_phase_right = phase_in(3, 1);
      s.sequence = stride_sequence(c, s.start_frame, s.end_frame);
      ++sequence_counts[s.sequence];
      s.sigma = loop_flatness(wave.shape.middleCols(s.start_frame, s.end_frame - s.start_frame),
                              &s.amplitude);
      c.strides.push_back(s);
    }
  }
  int best = 0;
  for (const auto& [sequence, count] : sequence_counts) {
    if (count > best) {
      best = count;
      c.sequence = sequence;
    }
  }
  return c;
}

nlohmann::json coordination_summary(const Coordination& c) {
  nlohmann::json limbs = nlohmann::json::object();
  for (std::size_t l = 0; l < 4; ++l) {
    const auto& limb = c.limbs[l];
    if (!limb.present) continue;
    limbs[kLimbNames[l]] = {
        {"body_part", limb.name},
        {"footfalls", limb.footfalls.size()},
        {"duty_factor", limb.duty_factor},
        {"limb_body_phase",
         {{"circular_mean_deg", limb.body_phase.mean * 180.0 / std::numbers::pi},
          {"resultant_length", limb.body_phase.resultant_length},
          {"circular_sd_deg", limb.body_phase.standard_deviation * 180.0 / std::numbers::pi},
          {"rayleigh_z", limb.body_phase.rayleigh_z},
          {"rayleigh_p", limb.body_phase.rayleigh_p},
          {"n", limb.body_phase.n},
          {"verdict", limb.verdict}}}};
  }
  return {{"stance_speed_bl_per_s", c.stance_speed},
          {"duty_factor", c.duty_factor},
          {"limb_phase", c.limb_phase},
          {"limb_phase_sd", c.limb_phase_sd},
          {"limb_phase_definition",
           "fraction of the hind stride by which the same-side fore footfall follows the hind "
           "footfall"},
          {"footfall_sequence", c.sequence},
          {"hildebrand_class", c.hildebrand},
          {"strides", c.strides.size()},
          {"limbs", limbs}};
}

}  // namespace undulate::kinematics
