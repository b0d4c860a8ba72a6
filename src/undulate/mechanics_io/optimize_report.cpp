#include "undulate/mechanics_io/optimize_report.hpp"

#include <cmath>
#include <numbers>

#include "undulate/core/error.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics_io/report.hpp"

namespace undulate::mechanics_io {
namespace {

using mechanics::GaitFamily;
using mechanics::kEllipseParameters;
using mechanics::OptimizeOptions;
using mechanics::OptimizeSummary;

constexpr const char* kKeys = "a, sigma, angle, cx, cy, direction";

int parameter_index(const std::string& key, const std::string& option) {
  for (std::size_t i = 0; i < kEllipseParameters.size(); ++i) {
    if (key == kEllipseParameters[i]) return static_cast<int>(i);
  }
  throw InputError(option + ": unknown key '" + key + "' (expected one of " + kKeys + ")");
}

nlohmann::json vector_json(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

nlohmann::json named(const std::vector<std::string>& names, const Eigen::VectorXd& x) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = x[static_cast<Eigen::Index>(i)];
  return out;
}

std::string pair(const Eigen::VectorXd& v) {
  return io::format_double(v[0]) + ";" + io::format_double(v[1]);
}

}  // namespace

void parse_family(const std::string& text, OptimizeOptions& options) {
  if (text == "ellipse") {
    options.family = GaitFamily::ellipse;
    return;
  }
  double harmonics = 0.0;
  if (text.rfind("fourier:", 0) == 0 && io::parse_double(text.substr(8), harmonics) &&
      harmonics >= 1.0 && harmonics <= 10.0 && harmonics == std::floor(harmonics)) {
    options.family = GaitFamily::fourier;
    options.harmonics = static_cast<int>(harmonics);
    return;
  }
  throw InputError("family " + text + ": expected ellipse or fourier:K with K from 1 to 10");
}

void apply_fix(const std::string& text, OptimizeOptions& options) {
  const std::string option = "fix " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(option + ": expected KEY=VALUE (KEY: " + kKeys + ")");
  const std::string key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  const bool fourier = options.family == GaitFamily::fourier;
  if (fourier && key != "cx" && key != "cy") {
    throw InputError(option + ": a Fourier family has no '" + key + "'; it fixes only cx, cy");
  }
  if (key == "direction") {
    if (value != "cw" && value != "ccw") {
      throw InputError(option + ": direction must be cw or ccw, got '" + value + "'");
    }
    options.clockwise = value == "cw";
    return;
  }
  const int index = parameter_index(key, option);
  double number = 0.0;
  if (!io::parse_double(value, number) || !std::isfinite(number)) {
    throw InputError(option + ": expected a finite number, got '" + value + "'");
  }
  if (key == "a" && number <= 0.0) throw InputError(option + ": a must be > 0");
  if (key == "sigma" && (number < 0.0 || number > 1.0)) {
    throw InputError(option + ": sigma must be in [0, 1]");
  }
  options.fixed[static_cast<std::size_t>(index)] = number;
}

void apply_free(const std::string& key, OptimizeOptions& options) {
  if (key == "direction") {
    options.clockwise.reset();
    return;
  }
  options.fixed[static_cast<std::size_t>(parameter_index(key, "free " + key))].reset();
}

void parse_amplitude(const std::string& text, OptimizeOptions& options) {
  const auto colon = text.find(':');
  double lo = 0.0;
  double hi = 0.0;
  if (colon == std::string::npos || !io::parse_double(text.substr(0, colon), lo) ||
      !io::parse_double(text.substr(colon + 1), hi) || !(lo > 0.0) || !(hi >= lo) ||
      !std::isfinite(hi)) {
    throw InputError("amplitude " + text + ": expected MIN:MAX with 0 < MIN <= MAX");
  }
  options.amplitude = {lo, hi};
}

std::string optimum_spec(const OptimizeOptions& options, const OptimizeSummary& summary) {
  if (!summary.gait) return "";
  const mechanics::FourierGait& gait = *summary.gait;
  if (options.family == GaitFamily::ellipse) {
    // Every parameter, fixed or free, read back from the loop's first harmonic.
    const Eigen::Vector2d major = gait.shape(0.0) - gait.offset();
    const Eigen::Vector2d minor = gait.velocity(0.0);
    const double a = major.norm();
    return "ellipse:a=" + io::format_double(a) +
           ",sigma=" + io::format_double(a > 0.0 ? minor.norm() / a : 0.0) + ",angle=" +
           io::format_double(std::atan2(major.y(), major.x()) * 180.0 / std::numbers::pi) +
           ",cx=" + io::format_double(gait.offset()[0]) +
           ",cy=" + io::format_double(gait.offset()[1]) +
           ",direction=" + (summary.clockwise ? "cw" : "ccw");
  }
  // FourierGait keeps a_k, b_k internally; recover them by sampling (exact for K harmonics).
  const int k_max = gait.harmonics();
  const int samples = 4 * k_max + 4;
  std::string spec = "fourier:c0=" + pair(gait.offset());
  for (int k = 1; k <= k_max; ++k) {
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int i = 0; i < samples; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / samples;
      const Eigen::VectorXd r = gait.shape(phi) - gait.offset();
      a += r * (2.0 * std::cos(k * phi) / samples);
      b += r * (2.0 * std::sin(k * phi) / samples);
    }
    spec += ",a" + std::to_string(k) + "=" + pair(a) + ",b" + std::to_string(k) + "=" + pair(b);
  }
  return spec;
}

nlohmann::json optimize_summary(const mechanics::Model& model, const OptimizeOptions& options,
                                const OptimizeSummary& summary) {
  const bool ellipse = options.family == GaitFamily::ellipse;
  nlohmann::json fixed = nlohmann::json::object();
  for (std::size_t i = 0; i < options.fixed.size(); ++i) {
    if (options.fixed[i] && (ellipse || i >= 3)) fixed[kEllipseParameters[i]] = *options.fixed[i];
  }
  if (ellipse) {
    fixed["direction"] =
        options.clockwise ? nlohmann::json(*options.clockwise ? "cw" : "ccw") : nlohmann::json();
  }
  nlohmann::json bounds = nlohmann::json::object();
  for (std::size_t i = 0; i < summary.parameters.size(); ++i) {
    bounds[summary.parameters[i]] = {summary.lower[i], summary.upper[i]};
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : summary.runs) {
    runs.push_back(
        {{"stage", run.stage},
         {"start", run.index},
         {"direction", run.clockwise ? "cw" : "ccw"},
         {"initial", named(summary.parameters, run.initial)},
         {"final", named(summary.parameters, run.final)},
         {"evaluations", run.evaluations},
         {"objective", run.objective},
         {"nlopt_result", run.nlopt_result},
         {"result", run.result},
         {"converged", run.converged},
         {"feasible", run.feasible},
         {"failure", run.failure.empty() ? nlohmann::json() : nlohmann::json(run.failure)},
         {"note", run.note.empty() ? nlohmann::json() : nlohmann::json(run.note)}});
  }
  const bool stokes = options.objective == mechanics::OptimizeObjective::stokes;
  nlohmann::json search = {
      {"family", ellipse ? "ellipse" : "fourier:" + std::to_string(options.harmonics)},
      {"objective", stokes ? "stokes" : "exact"},
      {"objective_description",
       std::string(stokes ? "interpolated Stokes integral of H_x over the loop"
                          : "exact_x (Stokes multi-start, then the best start polished exactly)") +
           (options.per_path_length ? " per unit path length in shape space" : "")},
      {"maximised_unit", options.per_path_length ? "BL/cycle per " + model.shape_unit + " of path"
                                                 : std::string("BL/cycle")},
      {"per_path_length", options.per_path_length},
      {"algorithm", summary.algorithm},
      {"starts", options.starts},
      {"start_points", "Halton points (bases 2, 3, 5, 7, 11) in the free parameters' box"},
      {"window", {{"r1", options.window_r1}, {"r2", options.window_r2}}},
      {"amplitude_bounds", options.amplitude},
      {"fixed", fixed},
      {"bounds", bounds},
      {"angle_unit", "deg"},
      {"no_tipover", options.no_tipover},
      {"no_collision", options.no_collision},
      {"tipover_samples", options.tipover_samples},
      {"stokes_field",
       {{"points_per_axis", options.field_points},
        {"interpolation", "bicubic (Keys cubic convolution, a = -1/2)"},
        {"quadrature", "cone from the loop's centre: 12 Gauss-Legendre radial x 96 phases"},
        {"solver", solver_stats_json(summary.field_stats)}}},
      {"tolerances",
       {{"xtol_scaled", options.xtol},
        {"ftol_rel", options.ftol_rel},
        {"max_evaluations", options.max_evaluations},
        {"polish_xtol_scaled", options.polish_xtol},
        {"polish_ftol_rel", options.polish_ftol_rel},
        {"polish_evaluations", options.polish_evaluations},
        {"objective_steps", options.objective_integration.steps}}}};

  nlohmann::json optimum = nullptr;
  if (summary.gait) {
    const auto& result = summary.displacement;
    optimum = {{"parameters", named(summary.parameters, summary.parameters_at_optimum)},
               {"direction", summary.clockwise ? "cw" : "ccw"},
               {"spec", optimum_spec(options, summary)},
               {"objective", summary.objective},
               {"exact_x", result.exact.x()},
               {"stokes_x", result.stokes ? nlohmann::json(result.stokes->x()) : nlohmann::json()},
               {"interpolated_stokes",
                {{"x", summary.interpolated_stokes.x()},
                 {"y", summary.interpolated_stokes.y()},
                 {"theta", summary.interpolated_stokes.z()}}},
               {"path_length", summary.path_length},
               {"exact_per_path_length", result.exact.x() / summary.path_length},
               {"gait", gait_summary(model, *summary.gait, options.report, result)}};
    if (ellipse) {
      const Eigen::Vector2d major = summary.gait->shape(0.0) - summary.gait->offset();
      const double a = major.norm();
      optimum["amplitude"] = a;
      optimum["sigma"] = a > 0.0 ? summary.gait->velocity(0.0).norm() / a : 0.0;
      optimum["angle_deg"] = std::atan2(major.y(), major.x()) * 180.0 / std::numbers::pi;
      optimum["centre"] = vector_json(summary.gait->offset());
    }
  }
  return {{"model", model.name},
          {"search", search},
          {"status", summary.success ? "ok" : "failed"},
          {"success", summary.success},
          {"message", summary.message},
          {"total_evaluations", summary.total_evaluations},
          {"best_run", summary.best ? nlohmann::json(*summary.best) : nlohmann::json()},
          {"optimum", optimum},
          {"history", runs}};
}

}  // namespace undulate::mechanics_io
