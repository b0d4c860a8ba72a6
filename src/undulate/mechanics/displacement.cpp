#include "undulate/mechanics/displacement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The body velocity as the integrator calls it, reporting each finished step to `on_work`.
std::function<Twist(double)> reporting(std::function<Twist(double)> velocity,
                                       const LieIntegrationOptions& integration,
                                       const std::function<void()>& on_work) {
  if (!on_work) return velocity;
  const int calls_per_step = integration.scheme == LieScheme::magnus4 ? 2 : 1;
  return [velocity = std::move(velocity), calls_per_step, &on_work, calls = 0](double phi) mutable {
    const Twist xi = velocity(phi);
    if (++calls % calls_per_step == 0) on_work();
    return xi;
  };
}

bool has_stokes(const Model& model, const FourierGait& gait) {
  return gait.shape_dim() == 2 && !model.limbs.depends_on_phase();
}

Pose integrate_exact(const Model& model, const FourierGait& gait,
                     const LieIntegrationOptions& integration, MechanicsWorkspace& workspace,
                     const std::function<void()>& on_work) {
  Twist previous;
  double previous_speed = 0.0;
  auto velocity = [&](double phi) {
    const Eigen::VectorXd r_dot = gait.velocity(phi);
    const double speed = r_dot.norm();
    const bool warm = previous_speed > 0.0 && speed > 0.0;
    const Twist guess = previous * (warm ? speed / previous_speed : 0.0);
    previous = body_velocity(model, gait.shape(phi), r_dot, workspace, warm ? &guess : nullptr,
                             phi / kTwoPi);
    previous_speed = speed;
    return previous;
  };
  return integrate_body_velocity(reporting(velocity, integration, on_work), 0.0, kTwoPi,
                                 integration);
}

Pose integrate_linear(const Model& model, const FourierGait& gait,
                      const LieIntegrationOptions& integration, MechanicsWorkspace& workspace,
                      const std::function<void()>& on_work) {
  Eigen::Matrix3Xd previous;
  auto velocity = [&](double phi) {
    const Eigen::Matrix3Xd a = local_connection(
        model, gait.shape(phi), workspace, previous.size() ? &previous : nullptr, phi / kTwoPi);
    previous = a;
    return Twist::from_vector(a * gait.velocity(phi));
  };
  return integrate_body_velocity(reporting(velocity, integration, on_work), 0.0, kTwoPi,
                                 integration);
}

constexpr int kTipoverSamples = 1000;

std::string short_number(double value) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.4g", value);
  return text.data();
}

}  // namespace

LoopContacts loop_contacts(const Model& model, const FourierGait& gait, int samples,
                           MechanicsWorkspace& workspace) {
  LoopContacts out;
  for (int i = 0; i <= samples; ++i) {
    const double phi = kTwoPi * i / samples;
    evaluate_contacts(model, gait.shape(phi), phi / kTwoPi, workspace);
    out.phase.push_back(phi);
    out.contact.push_back(workspace.contact);
    out.tipover.push_back(tips_over(model, workspace));
  }
  return out;
}

double tipover_fraction(const Model& model, const FourierGait& gait, int samples,
                        MechanicsWorkspace& workspace) {
  if (model.limbs.empty()) return 0.0;
  int tipped = 0;
  for (int i = 0; i < samples; ++i) {
    const double phi = kTwoPi * i / samples;
    evaluate_contacts(model, gait.shape(phi), phi / kTwoPi, workspace);
    tipped += tips_over(model, workspace) ? 1 : 0;
  }
  return static_cast<double>(tipped) / samples;
}

double collision_fraction(const Model& model, const FourierGait& gait, int samples,
                          MechanicsWorkspace& workspace) {
  int colliding = 0;
  for (int i = 0; i < samples; ++i) {
    const double phi = kTwoPi * i / samples;
    evaluate_contacts(model, gait.shape(phi), phi / kTwoPi, workspace);
    colliding += self_collides(workspace.body) ? 1 : 0;
  }
  return static_cast<double>(colliding) / samples;
}

StokesEstimate stokes_estimate_parts(const Model& model, const FourierGait& gait,
                                     const GaitOptions& options, MechanicsWorkspace& workspace) {
  UNDULATE_ASSERT(gait.shape_dim() == 2, "the Stokes estimate needs a 2-D shape space");
  if (model.limbs.depends_on_phase()) {
    throw InputError(model.name +
                     ": the contact schedule depends on the gait's phase, so the model has no "
                     "height function and no Stokes estimate; use a shape rule");
  }
  StokesEstimate out;
  std::vector<double> nodes;
  std::vector<double> weights;
  gauss_legendre(options.stokes_radial, nodes, weights);
  const Eigen::Vector2d centre = gait.offset();
  Eigen::Matrix3Xd hint;
  const double dphi = kTwoPi / options.stokes_angular;
  for (int i = 0; i < options.stokes_angular; ++i) {
    const double phi = i * dphi;
    const Eigen::Vector2d edge = gait.shape(phi) - centre;
    const Eigen::Vector2d tangent = gait.velocity(phi);
    // Cone map (ρ, φ) ↦ c + ρ(r(φ) − c): area element ρ (r − c) × r' dρ dφ, signed.
    const double cross = edge.x() * tangent.y() - edge.y() * tangent.x();
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const double rho = nodes[k];
      const Eigen::Vector2d r = centre + rho * edge;
      const Eigen::Matrix3Xd a =
          local_connection(model, r, workspace, hint.size() ? &hint : nullptr);
      hint = a;
      require_finite_connection(model, r, a);
      const HeightFunction h = height_function(model, r, a, options.connection, workspace);
      const double w = weights[k] * rho * cross * dphi;
      out.exterior_derivative += h.exterior_derivative * w;
      out.bracket += h.bracket * w;
    }
    if (options.on_work) options.on_work();
  }
  // Green's theorem on the cone map: ∬dA = ∮A·dr along the loop (the apex contributes nothing).
  // A is bounded where H is not (a steep contact switch), so the line integral stays accurate.
  const int line = std::max(4, options.stokes_line);
  const double dline = kTwoPi / line;
  hint.resize(3, 0);
  for (int i = 0; i < line; ++i) {
    const double phi = i * dline;
    const Eigen::Matrix3Xd a =
        local_connection(model, gait.shape(phi), workspace, hint.size() ? &hint : nullptr);
    hint = a;
    const Eigen::Vector3d xi = a * gait.velocity(phi);
    out.line_integral += xi * dline;
    out.scale += xi.cwiseAbs() * dline;
  }
  out.total = out.line_integral + out.bracket;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::abs(out.exterior_derivative(c) - out.line_integral(c));
    // A row that vanishes along the loop (a symmetric law's x row) has nothing to check.
    if (out.scale(c) > 1e-12)
      out.quadrature_error = std::max(out.quadrature_error, gap / out.scale(c));
  }
  out.smooth = out.quadrature_error <= kStokesQuadratureTolerance;
  if (!out.smooth) {
    const std::array<const char*, 3> names{"x", "y", "theta"};
    int worst = 0;
    double worst_gap = -1.0;
    for (int c = 0; c < 3; ++c) {
      const double gap =
          out.scale(c) > 1e-12
              ? std::abs(out.exterior_derivative(c) - out.line_integral(c)) / out.scale(c)
              : 0.0;
      if (gap > worst_gap) {
        worst_gap = gap;
        worst = c;
      }
    }
    out.warning = "the height function is not smooth on this loop: the cone quadrature of dA_" +
                  std::string(names[static_cast<std::size_t>(worst)]) + " gives " +
                  short_number(out.exterior_derivative(worst)) + ", the line integral of A " +
                  short_number(out.line_integral(worst)) + " (relative gap " +
                  short_number(out.quadrature_error) + " > " +
                  short_number(kStokesQuadratureTolerance) +
                  "); the Stokes estimate uses the line integral, but H sampled on a grid "
                  "(field maps, optimize's Stokes objective) is not to be trusted here";
  }
  return out;
}

Eigen::Vector3d stokes_estimate(const Model& model, const FourierGait& gait,
                                const GaitOptions& options, MechanicsWorkspace& workspace) {
  return stokes_estimate_parts(model, gait, options, workspace).total;
}

Pose exact_displacement(const Model& model, const FourierGait& gait,
                        const LieIntegrationOptions& integration, MechanicsWorkspace& workspace) {
  return integrate_exact(model, gait, integration, workspace, {});
}

std::size_t gait_work(const Model& model, const FourierGait& gait, const GaitOptions& options) {
  const auto steps = static_cast<std::size_t>(options.integration.steps);
  std::size_t work = steps;
  if (options.estimate_error)
    work += static_cast<std::size_t>(std::max(1, options.integration.steps / 2));
  if (!model.is_linear()) work += steps;
  if (has_stokes(model, gait)) work += static_cast<std::size_t>(options.stokes_angular);
  return work;
}

GaitDisplacement gait_displacement(const Model& model, const FourierGait& gait,
                                   const GaitOptions& options, MechanicsWorkspace& workspace) {
  if (gait.shape_dim() != model.body.shape_dim()) {
    throw InputError("gait " + gait.description() + ": has " + std::to_string(gait.shape_dim()) +
                     " shape coordinates, the model " + std::to_string(model.body.shape_dim()));
  }
  const SolverStats before = workspace.stats;
  workspace.stats = SolverStats{};
  GaitDisplacement out;
  out.exact = integrate_exact(model, gait, options.integration, workspace, options.on_work);
  if (options.estimate_error) {
    LieIntegrationOptions coarse = options.integration;
    coarse.steps = std::max(1, coarse.steps / 2);
    const Pose half = integrate_exact(model, gait, coarse, workspace, options.on_work);
    const double factor = std::pow(2.0, order(coarse.scheme)) - 1.0;
    out.exact_error_estimate =
        std::max({std::abs(out.exact.x() - half.x()), std::abs(out.exact.y() - half.y()),
                  std::abs(wrap_angle(out.exact.theta() - half.theta()))}) /
        factor;
  }
  out.linear = model.is_linear()
                   ? out.exact
                   : integrate_linear(model, gait, options.integration, workspace, options.on_work);
  if (gait.shape_dim() != 2) {
    out.stokes_unavailable = "the Stokes estimate needs a 2-D shape space";
  } else if (!has_stokes(model, gait)) {
    out.stokes_unavailable =
        "the contact schedule depends on the gait's phase: there is no height function to "
        "integrate (only the exact and linear integrations use schedules)";
  } else {
    out.stokes_parts = stokes_estimate_parts(model, gait, options, workspace);
    out.stokes = out.stokes_parts->total;
  }
  out.tipover_fraction = tipover_fraction(model, gait, kTipoverSamples, workspace);
  auto finite = [](const Pose& g) {
    return std::isfinite(g.x()) && std::isfinite(g.y()) && std::isfinite(g.theta());
  };
  if (!finite(out.exact) || !finite(out.linear) || (out.stokes && !out.stokes->allFinite())) {
    throw ComputationError("gait " + gait.description() + " on " + model.name +
                           ": the displacement is not finite");
  }
  out.stats = workspace.stats;
  workspace.stats.merge(before);
  return out;
}

}  // namespace undulate::mechanics
