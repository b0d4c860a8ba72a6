#include "undulate/mechanics/model.hpp"

#include <filesystem>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

using io::Bounds;
using io::ConfigTable;

BodyFrame read_frame(const ConfigTable& body, bool chain, const Eigen::VectorXd& link_lengths) {
  const int links = static_cast<int>(link_lengths.size());
  const std::string fallback = chain && links % 2 == 1 ? "link-centre" : "com-mean";
  const std::string kind =
      body.string("frame", fallback,
                  chain ? std::vector<std::string>{"com-mean", "material-point", "link-centre"}
                        : std::vector<std::string>{"com-mean", "material-point"});
  // Both are read whatever the frame, so switching frames with --set needs no other edit.
  const double s = body.number("frame_s", 0.5, Bounds::closed(0.0, 1.0));
  const int link = chain ? body.integer("frame_link", (links + 1) / 2, 1, links) : 0;
  BodyFrame frame;
  if (kind == "com-mean") return frame;
  frame.kind = BodyFrame::Kind::material_point;
  if (kind == "material-point") {
    frame.s = s;
    return frame;
  }
  double start = 0.0;
  for (int k = 0; k < link - 1; ++k) start += link_lengths(k);
  frame.s = start + 0.5 * link_lengths(link - 1);
  return frame;
}

Body read_backbone(const ConfigTable& body, std::string& unit) {
  unit = "1/BL";
  const int elements = body.integer("elements", 64, 2, 100000);
  const int points = body.integer("points_per_element", 1, 1, 16);
  std::vector<CurvatureMode> modes;
  if (body.has("modes")) {
    for (const auto& mode : body.tables("modes")) {
      const std::string kind = mode.string("kind", "sin", {"sin", "cos", "power"});
      if (kind == "power") {
        modes.push_back(
            {CurvatureMode::Kind::power, mode.number("power", 0.0, Bounds::non_negative())});
      } else {
        modes.push_back({kind == "sin" ? CurvatureMode::Kind::sine : CurvatureMode::Kind::cosine,
                         mode.number("frequency", 1.0, Bounds::positive())});
      }
      mode.finish();
    }
    if (modes.empty()) body.fail("modes", "the curvature basis is empty");
  } else {
    modes = serpenoid_modes(body.number("spatial_frequency", 1.0, Bounds::positive()));
  }
  const BodyFrame frame = read_frame(body, false, Eigen::VectorXd());
  return Body::curvature_backbone(std::move(modes), elements, frame, points);
}

Body read_chain(const ConfigTable& body, std::string& unit) {
  unit = "rad";
  const int links = body.integer("links", 3, 2, 10000);
  std::vector<double> lengths = body.numbers(
      "lengths", std::vector<double>(static_cast<std::size_t>(links), 1.0), Bounds::positive());
  if (static_cast<int>(lengths.size()) != links) {
    body.fail("lengths", "has " + std::to_string(lengths.size()) + " entries for " +
                             std::to_string(links) + " links");
  }
  Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(links - 1, links - 1);
  if (body.has("joint_basis")) {
    const auto rows = body.matrix("joint_basis");
    if (static_cast<int>(rows.size()) != links - 1 || rows.front().empty()) {
      body.fail("joint_basis", "needs one row per joint (" + std::to_string(links - 1) + ")");
    }
    basis.resize(links - 1, static_cast<int>(rows.front().size()));
    for (int i = 0; i < basis.rows(); ++i) {
      for (int j = 0; j < basis.cols(); ++j) {
        basis(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      }
    }
  }
  Eigen::VectorXd normalised(links);
  double total = 0.0;
  for (double l : lengths) total += l;
  for (int k = 0; k < links; ++k) normalised(k) = lengths[static_cast<std::size_t>(k)] / total;
  const int points = body.integer("points_per_link", 2, 1, 64);
  const BodyFrame frame = read_frame(body, true, normalised);
  return Body::link_chain(lengths, basis, frame, points);
}

ForceLaw read_law(const ConfigTable& substrate) {
  const std::string law = substrate.string("law", "viscous", {"viscous", "coulomb", "granular"});
  if (law == "viscous") return ViscousLaw{substrate.number("drag_ratio", 2.0, Bounds::positive())};
  if (law == "coulomb") {
    return CoulombLaw{substrate.number("mu_t", 2.0, Bounds::positive()),
                      substrate.number("mu_f", 1.0, Bounds::positive()),
                      substrate.number("mu_b", 1.5, Bounds::positive())};
  }
  return GranularLaw{substrate.number("c_s", 0.51, Bounds::non_negative()),
                     substrate.number("c_f", 0.28, Bounds::positive()),
                     substrate.number("gamma0", 4.06, Bounds::non_negative())};
}

std::array<double, 2> read_range(const ConfigTable& table, std::string_view key,
                                 std::array<double, 2> fallback) {
  const auto values = table.numbers(key, {fallback[0], fallback[1]});
  if (values.size() != 2 || !(values[0] < values[1])) {
    table.fail(key, "expected [lower, upper] with lower < upper");
  }
  return {values[0], values[1]};
}

const char* kPurcell =
    R"(# Purcell's three-link swimmer in a viscous fluid (science.md §8): equal links of 1/3 BL,
# drag ratio k = 2, body frame at the middle link. Shape r = (α₁, α₂), joint angles in rad.
name = "purcell-viscous"

[body]
kind = "chain"
links = 3
lengths = [1.0, 1.0, 1.0]
points_per_link = 2
frame = "link-centre"
frame_link = 2

[substrate]
law = "viscous"
drag_ratio = 2.0

[field]
r1 = [-2.0, 2.0]
r2 = [-2.0, 2.0]
points = 51
)";

std::string serpenoid(const std::string& name, const std::string& law_block) {
  return "# Continuous serpenoid body, kappa(s) = w1 sin(2 pi xi s) + w2 cos(2 pi xi s) (paper eq. "
         "1),\n"
         "# xi = 1 wave per BL, 64 elements, body frame com-mean. Shape r = (w1, w2) in 1/BL.\n"
         "name = \"" +
         name +
         "\"\n\n"
         "[body]\nkind = \"backbone\"\nelements = 64\nspatial_frequency = 1.0\nframe = "
         "\"com-mean\"\n\n"
         "[substrate]\n" +
         law_block + "\n[field]\nr1 = [-8.0, 8.0]\nr2 = [-8.0, 8.0]\npoints = 51\n";
}

}  // namespace

Model read_model(io::ConfigDocument& document) {
  const ConfigTable root = ConfigTable::root(document);
  const std::string name = root.string("name", document.source(), {});
  const ConfigTable body_table = root.table("body");
  const std::string kind = body_table.string("kind", "backbone", {"backbone", "chain"});
  std::string unit;
  Body body = kind == "chain" ? read_chain(body_table, unit) : read_backbone(body_table, unit);
  body_table.finish();

  const ConfigTable substrate = root.table("substrate");
  ForceLaw law = read_law(substrate);
  substrate.finish();

  const ConfigTable solver_table = root.table("solver");
  SolverOptions solver;
  solver.tolerance = solver_table.number("tolerance", solver.tolerance, Bounds::positive());
  solver.max_iterations = solver_table.integer("max_iterations", solver.max_iterations, 1, 100000);
  solver.regulariser = solver_table.number("regulariser", solver.regulariser, Bounds::positive());
  solver_table.finish();

  const ConfigTable field_table = root.table("field");
  FieldWindow field;
  field.r1 = read_range(field_table, "r1", field.r1);
  field.r2 = read_range(field_table, "r2", field.r2);
  field.points = field_table.integer("points", field.points, 2, 2001);
  field_table.finish();
  root.finish();
  return Model{name, std::move(body), law, solver, field, unit};
}

const std::vector<Preset>& model_presets() {
  static const std::vector<Preset> presets = {
      {"purcell-viscous", "three-link Purcell swimmer, viscous drag k = 2 (science.md §8)",
       kPurcell},
      {"serpenoid-viscous", "serpenoid body (xi = 1, 64 elements), viscous drag k = 2",
       serpenoid("serpenoid-viscous", "law = \"viscous\"\ndrag_ratio = 2.0\n")},
      {"serpenoid-coulomb",
       "serpenoid body, anisotropic Coulomb friction (mu_t 2, mu_f 1, mu_b 1.5)",
       serpenoid("serpenoid-coulomb", "law = \"coulomb\"\nmu_t = 2.0\nmu_f = 1.0\nmu_b = 1.5\n")},
      {"serpenoid-granular",
       "serpenoid body, granular resistive force (C_S 0.51, C_F 0.28, gamma0 4.06)",
       serpenoid("serpenoid-granular",
                 "law = \"granular\"\nc_s = 0.51\nc_f = 0.28\ngamma0 = 4.06\n")},
  };
  return presets;
}

io::ConfigDocument open_model_document(const std::string& name_or_path) {
  if (std::filesystem::is_regular_file(name_or_path)) {
    return io::ConfigDocument::from_file(name_or_path);
  }
  for (const auto& preset : model_presets()) {
    if (preset.name == name_or_path) {
      return io::ConfigDocument::parse(preset.toml, "preset " + preset.name);
    }
  }
  std::string names;
  for (const auto& preset : model_presets()) names += (names.empty() ? "" : ", ") + preset.name;
  throw InputError(name_or_path + ": no such model file or preset (presets: " + names + ")");
}

Model load_model(const std::string& name_or_path, const std::vector<std::string>& overrides,
                 nlohmann::json* resolved_parameters) {
  io::ConfigDocument document = open_model_document(name_or_path);
  for (const auto& assignment : overrides) document.set(assignment);
  Model model = read_model(document);
  if (resolved_parameters != nullptr) *resolved_parameters = document.resolved();
  return model;
}

}  // namespace undulate::mechanics
