#include "undulate/mechanics/report.hpp"

#include <cmath>
#include <numbers>

namespace undulate::mechanics {
namespace {

nlohmann::json pose_json(double x, double y, double theta) {
  return {{"x", x}, {"y", y}, {"theta", theta}};
}

nlohmann::json pose_json(const Pose& g) {
  return pose_json(g.x(), g.y(), g.theta());
}

}  // namespace

nlohmann::json conventions_json() {
  return {
      {"frame", "world right-handed, y up; body +x toward the head"},
      {"connection", "xi = A(r) r_dot (GSP writes xi = -A r_dot: A_undulate = -A_GSP)"},
      {"height_function", "H = dA + [A1, A2], dA = dA2/dr1 - dA1/dr2; ccw loops integrate +H"},
      {"displacement", "body frame at the start of the cycle, BL and rad per cycle"},
      {"curvature_sign", "kappa > 0 where the head-to-tail trace turns counter-clockwise"},
  };
}

std::vector<io::Column> field_columns(const Model& model) {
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

std::vector<std::vector<double>> field_rows(const Field& field) {
  std::vector<std::vector<double>> rows;
  rows.reserve(field.points.size());
  for (const auto& p : field.points) {
    const auto& a = p.connection;
    const auto& h = p.height;
    rows.push_back({p.shape.x(), p.shape.y(), a(0, 0), a(0, 1), a(1, 0), a(1, 1), a(2, 0), a(2, 1),
                    h.total.x(), h.total.y(), h.total.z(), h.exterior_derivative.x(),
                    h.exterior_derivative.y(), h.exterior_derivative.z(), h.bracket.x(),
                    h.bracket.y(), p.linearity_error});
  }
  return rows;
}

nlohmann::json field_summary(const Model& model, const Field& field) {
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
      {"solver", field.stats.to_json()},
      {"linearity",
       {{"worst_relative_error", field.worst_linearity_error},
        {"at_shape", {field.worst_linearity_shape.x(), field.worst_linearity_shape.y()}},
        {"definition", "max over sampled unit directions u of |xi(r,u) - A(r)u| / |xi(r,u)|"}}},
      {"columns", io::describe_columns(field_columns(model))},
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
  } else {
    displacement["stokes"] = nullptr;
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
          {"integration",
           {{"scheme", name(options.integration.scheme)},
            {"order", order(options.integration.scheme)},
            {"steps", options.integration.steps},
            {"error_estimate", options.estimate_error ? nlohmann::json(result.exact_error_estimate)
                                                      : nlohmann::json(nullptr)}}},
          {"stokes_quadrature",
           {{"radial_gauss_points", options.stokes_radial},
            {"phase_points", options.stokes_angular},
            {"derivative_step", options.connection.derivative_step}}},
          {"solver", result.stats.to_json()}};
}

std::vector<io::Column> loop_columns(const Model& model) {
  std::vector<io::Column> columns = {{"phi", "rad"}};
  for (int i = 0; i < model.body.shape_dim(); ++i) {
    columns.push_back({"r" + std::to_string(i + 1), model.shape_unit});
  }
  return columns;
}

std::vector<std::vector<double>> loop_rows(const FourierGait& gait, int samples) {
  std::vector<std::vector<double>> rows;
  for (int i = 0; i <= samples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / samples;
    const Eigen::VectorXd r = gait.shape(phi);
    std::vector<double> row = {phi};
    row.insert(row.end(), r.data(), r.data() + r.size());
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace undulate::mechanics
