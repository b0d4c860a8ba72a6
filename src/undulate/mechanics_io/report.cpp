#include "undulate/mechanics_io/report.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "undulate/core/error.hpp"
#include "undulate/mechanics/hodge.hpp"
#include "undulate/mechanics/vector_isa.hpp"

namespace undulate::mechanics_io {

namespace {

nlohmann::json pose_json(double x, double y, double theta) {
  return {{"x", x}, {"y", y}, {"theta", theta}};
}

nlohmann::json pose_json(const Pose& g) {
  return pose_json(g.x(), g.y(), g.theta());
}

std::vector<io::Column> contact_columns(const Model& model) {
  std::vector<io::Column> columns;
  if (model.limbs.empty()) return columns;
  for (const auto& leg : model.limbs.legs) columns.push_back({"contact_" + leg.name, "1"});
  columns.push_back({"tipover", "1 (0 or 1)"});
  return columns;
}

void append_contacts(std::vector<double>& row, const Eigen::VectorXd& contact, bool tipover) {
  if (contact.size() == 0) return;
  row.insert(row.end(), contact.data(), contact.data() + contact.size());
  row.push_back(tipover ? 1.0 : 0.0);
}

nlohmann::json law_json(const mechanics::ForceLaw& law) {
  return std::visit(
      [](const auto& l) {
        using Law = std::decay_t<decltype(l)>;
        nlohmann::json out = {{"law", l.name()}};
        if constexpr (std::is_same_v<Law, mechanics::ViscousLaw>) {
          out["drag_ratio"] = l.drag_ratio;
        } else if constexpr (std::is_same_v<Law, mechanics::CoulombLaw>) {
          out.update({{"mu_t", l.mu_t}, {"mu_f", l.mu_f}, {"mu_b", l.mu_b}});
        } else {
          out.update({{"c_s", l.c_s}, {"c_f", l.c_f}, {"gamma0", l.gamma0}});
        }
        return out;
      },
      law);
}

}  // namespace

nlohmann::json solver_stats_json(const mechanics::SolverStats& stats) {
  return {{"solves", stats.solves},
          {"mean_iterations",
           stats.solves ? static_cast<double>(stats.iterations) / static_cast<double>(stats.solves)
                        : 0.0},
          {"max_iterations", stats.max_iterations},
          {"fallbacks", stats.fallbacks},
          {"failures", stats.failures},
          {"worst_relative_residual", stats.worst_residual},
          // The vector copy of the force sums (nonlinear laws' segments, a linear model's
          // LinearConnection), which the last bits depend on (docs/mechanics.md).
          {"vector_isa", mechanics::name(mechanics::vector_isa())}};
}

nlohmann::json limbs_json(const Model& model) {
  const mechanics::Limbs& limbs = model.limbs;
  if (limbs.empty()) return nullptr;
  nlohmann::json legs = nlohmann::json::array();
  for (const auto& leg : limbs.legs) {
    legs.push_back({{"name", leg.name},
                    {"girdle", leg.girdle},
                    {"side", leg.side > 0 ? "left" : "right"},
                    {"length_bl", leg.length}});
  }
  return {{"legs", legs},
          {"contact_rule", mechanics::name(limbs.rule)},
          {"contact_width", limbs.contact_width},
          {"gamma", limbs.weight_share},
          {"belly_width_bl", limbs.belly_width},
          {"foot_law", law_json(limbs.foot_law)},
          {"trunk_law", law_json(model.law)}};
}

nlohmann::json conventions_json() {
  return {
      {"frame", "world right-handed, y up; body +x toward the head"},
      {"connection", "xi = A(r) r_dot (GSP writes xi = -A r_dot: A_undulate = -A_GSP)"},
      {"height_function", "H = dA + [A1, A2], dA = dA2/dr1 - dA1/dr2; ccw loops integrate +H"},
      {"displacement", "body frame at the start of the cycle, BL and rad per cycle"},
      {"curvature_sign", "kappa > 0 where the head-to-tail trace turns counter-clockwise"},
  };
}

std::vector<io::Column> connection_columns(const Model& model) {
  const std::string& r = model.shape_unit;
  const std::string a_lin = "BL/(" + r + ")";
  const std::string a_rot = "rad/(" + r + ")";
  const std::string h_lin = "BL/(" + r + ")^2";
  const std::string h_rot = "rad/(" + r + ")^2";
  return {{"r1", r},
          {"r2", r},
          {"A_x1", a_lin},
          {"A_x2", a_lin},
          {"A_y1", a_lin},
          {"A_y2", a_lin},
          {"A_theta1", a_rot},
          {"A_theta2", a_rot},
          {"H_x", h_lin},
          {"H_y", h_lin},
          {"H_theta", h_rot},
          {"dA_x", h_lin},
          {"dA_y", h_lin},
          {"dA_theta", h_rot},
          {"bracket_x", h_lin},
          {"bracket_y", h_lin},
          {"linearity_error", "1"}};
}

std::vector<io::Column> field_columns(const Model& model) {
  std::vector<io::Column> columns = connection_columns(model);
  for (auto& column : contact_columns(model)) columns.push_back(std::move(column));
  columns.push_back({"collision", "1 (0 or 1)"});
  return columns;
}

io::CsvRowFiller field_row_filler(const Model& model, const Field& field) {
  return [&model, &field](std::size_t r, std::span<double> values) {
    const auto& p = field.points[r];
    const auto& a = p.connection;
    const auto& h = p.height;
    const std::array<double, 17> fixed = {p.shape.x(),
                                          p.shape.y(),
                                          a(0, 0),
                                          a(0, 1),
                                          a(1, 0),
                                          a(1, 1),
                                          a(2, 0),
                                          a(2, 1),
                                          h.total.x(),
                                          h.total.y(),
                                          h.total.z(),
                                          h.exterior_derivative.x(),
                                          h.exterior_derivative.y(),
                                          h.exterior_derivative.z(),
                                          h.bracket.x(),
                                          h.bracket.y(),
                                          p.linearity_error};
    const auto legs = static_cast<std::size_t>(p.contact.size());
    const std::size_t contacts = model.limbs.empty() || legs == 0 ? 0 : legs + 1;
    UNDULATE_ASSERT(values.size() == fixed.size() + contacts + 1,
                    "field.csv row width differs from its columns");
    std::size_t c = 0;
    for (const double value : fixed) values[c++] = value;
    if (contacts > 0) {
      for (Eigen::Index leg = 0; leg < p.contact.size(); ++leg) values[c++] = p.contact(leg);
      values[c++] = p.tipover ? 1.0 : 0.0;
    }
    values[c++] = p.collision ? 1.0 : 0.0;
  };
}

namespace {

// The connection rows' natural Helmholtz–Hodge shares; null on a grid too small for it.
nlohmann::json decomposition_json(const Field& field) {
  if (field.grid.points1 < 3 || field.grid.points2 < 3) return nullptr;
  const auto shares = mechanics::connection_shares(field);
  nlohmann::json rows;
  const std::array<const char*, 3> names{"x", "y", "theta"};
  for (std::size_t c = 0; c < 3; ++c) {
    rows[names[c]] = {{"l2_norm", shares[c].norm},
                      {"curl_share", shares[c].divergence_free},
                      {"gradient_share", shares[c].curl_free},
                      {"harmonic_share", shares[c].harmonic}};
  }
  return {{"method",
           "natural Helmholtz-Hodge decomposition (Bhatia, Pascucci & Bremer) of each row "
           "(A_1, A_2) over the grid's window: V = d + r + h, d curl-free and r "
           "divergence-free from the window's own divergence and curl (free-space Green's "
           "function), h harmonic"},
          {"definition",
           "curl_share = ||r|| / ||V||, gradient_share = ||d|| / ||V||, harmonic_share = "
           "||h|| / ||V||, L2 norms over the window; the parts are not orthogonal"},
          {"rows", rows}};
}

}  // namespace

nlohmann::json discretisation_summary(const std::optional<mechanics::DiscretisationError>& error) {
  if (!error) {
    return {{"method", "none: the trunk is a chain of straight links, integrated exactly"}};
  }
  const double worst = error->height.maxCoeff();
  return {{"method",
           "A and H on a subgrid of the window recomputed with twice the body elements; max "
           "|difference| over the subgrid relative to the refined maximum (per row of A, per "
           "component of H)"},
          {"elements", error->elements},
          {"refined_elements", error->refined_elements},
          {"points", error->points},
          {"connection_error", error->connection},
          {"height_error", pose_json(error->height.x(), error->height.y(), error->height.z())},
          {"tolerance", kDiscretisationTolerance},
          {"converged", worst <= kDiscretisationTolerance}};
}

nlohmann::json field_summary(const Model& model, const Field& field) {
  long tipped = 0;
  long colliding = 0;
  for (const auto& point : field.points) {
    tipped += point.tipover ? 1 : 0;
    colliding += point.collision ? 1 : 0;
  }
  return {
      {"model", model.name},
      {"law", law_name(model.law)},
      {"shape_unit", model.shape_unit},
      {"grid",
       {{"r1", field.grid.r1},
        {"r2", field.grid.r2},
        {"points", {field.grid.points1, field.grid.points2}},
        {"order", "r1 varies fastest"}}},
      {"conventions", conventions_json()},
      {"solver", solver_stats_json(field.stats)},
      {"linearity",
       {{"worst_relative_error", field.worst_linearity_error},
        {"at_shape", {field.worst_linearity_shape.x(), field.worst_linearity_shape.y()}},
        {"definition", "max over sampled unit directions u of |xi(r,u) - A(r)u| / |xi(r,u)|"}}},
      {"columns", io::describe_columns(field_columns(model))},
      {"limbs", limbs_json(model)},
      {"tipover_points", tipped},
      {"collision_points", colliding},
      {"decomposition", decomposition_json(field)},
  };
}

nlohmann::json gait_summary(const Model& model, const FourierGait& gait, const GaitOptions& options,
                            const GaitDisplacement& result) {
  nlohmann::json displacement = {{"exact", pose_json(result.exact)},
                                 {"linear", pose_json(result.linear)}};
  nlohmann::json gaps = {
      {"exact_minus_linear",
       pose_json(result.exact.x() - result.linear.x(), result.exact.y() - result.linear.y(),
                 wrap_angle(result.exact.theta() - result.linear.theta()))}};
  if (result.stokes) {
    const Eigen::Vector3d& s = *result.stokes;
    displacement["stokes"] = pose_json(s.x(), s.y(), s.z());
    gaps["exact_minus_stokes"] =
        pose_json(result.exact.x() - s.x(), result.exact.y() - s.y(), result.exact.theta() - s.z());
    if (result.stokes_parts) {
      const auto& p = *result.stokes_parts;
      auto vec = [&](const Eigen::Vector3d& v) { return pose_json(v.x(), v.y(), v.z()); };
      displacement["stokes_check"] = {
          {"line_integral_of_A", vec(p.line_integral)},
          {"cone_quadrature_of_dA", vec(p.exterior_derivative)},
          {"cone_quadrature_of_bracket", vec(p.bracket)},
          {"row_scale", vec(p.scale)},
          {"quadrature_error", p.quadrature_error},
          {"tolerance", mechanics::kStokesQuadratureTolerance},
          {"smooth", p.smooth},
          {"warning", p.warning.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.warning)},
          {"definition",
           "stokes = line_integral_of_A + cone_quadrature_of_bracket (Green's theorem for the dA "
           "part); quadrature_error = max over rows of |cone_quadrature_of_dA - "
           "line_integral_of_A| / row_scale, row_scale = the integral of |A_i r'| over the "
           "loop; smooth = quadrature_error <= tolerance"}};
    }
  } else {
    displacement["stokes"] = nullptr;
    displacement["stokes_unavailable"] = result.stokes_unavailable;
  }
  const double speed = std::hypot(result.exact.x(), result.exact.y());
  nlohmann::json loop = {{"description", gait.description()},
                         {"harmonics", gait.harmonics()},
                         {"offset", std::vector<double>(gait.offset().data(),
                                                        gait.offset().data() + gait.shape_dim())}};
  if (gait.shape_dim() == 2) {
    loop["signed_area"] = gait.signed_area();
    loop["direction"] = gait.signed_area() >= 0 ? "ccw" : "cw";
  }
  return {{"model", model.name},
          {"law", law_name(model.law)},
          {"gait", loop},
          {"conventions", conventions_json()},
          {"units", {{"x", "BL/cycle"}, {"y", "BL/cycle"}, {"theta", "rad/cycle"}}},
          {"displacement", displacement},
          {"gaps", gaps},
          {"speed_bl_per_cycle", speed},
          {"forward_bl_per_cycle", result.exact.x()},
          {"tipover_fraction", result.tipover_fraction},
          {"limbs", limbs_json(model)},
          {"integration",
           {{"scheme", name(options.integration.scheme)},
            {"order", order(options.integration.scheme)},
            {"steps", options.integration.steps},
            {"error_estimate", options.estimate_error ? nlohmann::json(result.exact_error_estimate)
                                                      : nlohmann::json(nullptr)}}},
          {"stokes_quadrature",
           {{"radial_gauss_points", options.stokes_radial},
            {"phase_points", options.stokes_angular},
            {"line_integral_points", options.stokes_line},
            {"derivative_step", options.connection.derivative_step}}},
          {"solver", solver_stats_json(result.stats)}};
}

std::vector<io::Column> loop_columns(const Model& model) {
  std::vector<io::Column> columns = {{"phi", "rad"}};
  for (int i = 0; i < model.body.shape_dim(); ++i) {
    columns.push_back({"r" + std::to_string(i + 1), model.shape_unit});
  }
  for (auto& column : contact_columns(model)) columns.push_back(std::move(column));
  return columns;
}

std::vector<std::vector<double>> loop_rows(const Model& model, const FourierGait& gait,
                                           int samples) {
  mechanics::MechanicsWorkspace workspace;
  const mechanics::LoopContacts contacts =
      mechanics::loop_contacts(model, gait, samples, workspace);
  std::vector<std::vector<double>> rows;
  for (int i = 0; i <= samples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::VectorXd r = gait.shape(contacts.phase[k]);
    std::vector<double> row = {contacts.phase[k]};
    row.insert(row.end(), r.data(), r.data() + r.size());
    append_contacts(row, contacts.contact[k], contacts.tipover[k]);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace undulate::mechanics_io
