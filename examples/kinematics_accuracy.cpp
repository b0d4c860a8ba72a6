// Prints the accuracy table of docs/kinematics.md: synthetic trials (21 points, 300 frames, 3 %
// dropouts, y-down pixels) with known ξ and σ, at three noise levels, five seeds each; worst
// errors of σ, σ_ellipse, ξ, and the relative RMS error of κ(s, t) for both curvature estimators.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "undulate/kinematics/analysis.hpp"
#include "undulate/kinematics/synthetic.hpp"

using namespace undulate::kinematics;

int main() {
  std::printf(
      "| noise (BL) | sigma | max abs error sigma | sigma_ellipse | xi | kappa rel. RMS, spline | "
      "kappa rel. RMS, blurred segment |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (double noise : {0.0, 0.01, 0.02}) {
    for (double sigma : {0.0, 0.5, 1.0}) {
      double err_sigma = 0, err_ellipse = 0, err_xi = 0, err_kappa[2] = {0, 0};
      for (unsigned seed = 1; seed <= 5; ++seed) {
        SyntheticTrial spec;
        spec.sigma = sigma;
        spec.noise = noise;
        spec.seed = seed;
        spec.dropout = 0.03;
        spec.xi = 0.6 + 0.1 * seed;
        spec.orientation_deg = 17.0 * seed;
        const auto tracks = make_synthetic_trial(spec);
        for (int e = 0; e < 2; ++e) {
          TrialConfig config;
          config.fps = spec.fps;
          config.curvature.estimator =
              e == 0 ? CurvatureEstimator::spline : CurvatureEstimator::blurred_segment;
          const TrialAnalysis a = analyze_tracks(tracks, config);
          double error = 0, total = 0;
          for (int t = 0; t < a.frames_total; ++t) {
            if (!a.usable[static_cast<std::size_t>(t)]) continue;
            const Eigen::Vector2d w = synthetic_shape(spec, t);
            for (Eigen::Index k = 0; k < a.s_grid.size(); ++k) {
              const double phase = 2 * std::numbers::pi * spec.xi * a.s_grid(k);
              const double truth = w.x() * std::sin(phase) + w.y() * std::cos(phase);
              error += std::pow(a.curvature(t, k) - truth, 2);
              total += truth * truth;
            }
          }
          err_kappa[e] = std::max(err_kappa[e], std::sqrt(error / total));
          if (e == 0) {
            err_sigma = std::max(err_sigma, std::abs(a.loop.sigma - sigma));
            err_ellipse = std::max(err_ellipse, std::abs(a.loop.sigma_ellipse - sigma));
            err_xi = std::max(err_xi, std::abs(a.xi - spec.xi));
          }
        }
      }
      std::printf("| %.2f | %.1f | %.4f | %.4f | %.4f | %.2f | %.2f |\n", noise, sigma, err_sigma,
                  err_ellipse, err_xi, err_kappa[0], err_kappa[1]);
    }
  }
}
