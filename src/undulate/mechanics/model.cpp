#include "undulate/mechanics/model.hpp"

namespace undulate::mechanics {

bool Model::is_linear() const {
  return mechanics::is_linear(law) && (limbs.empty() || mechanics::is_linear(limbs.foot_law));
}

bool Model::is_odd() const {
  return mechanics::is_odd(law) && (limbs.empty() || mechanics::is_odd(limbs.foot_law));
}

bool Model::is_smooth() const {
  return mechanics::is_smooth(law) && (limbs.empty() || mechanics::is_smooth(limbs.foot_law));
}

bool Model::splits_segments() const {
  return trunk_quadrature == TrunkQuadrature::split_segments && !mechanics::is_linear(law);
}

Model resolve_quadrature(const Model& model, Model::TrunkQuadrature choice) {
  Model resolved = model;
  if (resolved.trunk_quadrature == Model::TrunkQuadrature::automatic) {
    resolved.trunk_quadrature = choice;
  }
  return resolved;
}

void evaluate_contacts(const Model& model, const Eigen::VectorXd& r, std::optional<double> phase,
                       MechanicsWorkspace& workspace) {
  workspace.evaluated_shape.resize(0);  // none while (or if an error stops) evaluating
  model.body.evaluate(r, workspace.body, model.limbs.girdles, model.splits_segments());
  contact_values(model.limbs, r, phase, workspace.contact);
  assemble_contacts(model.law, model.limbs, workspace.body,
                    load_share(model.limbs, workspace.contact), model.splits_segments(),
                    workspace.contacts);
  workspace.evaluated_shape = r;
  workspace.evaluated_phase = phase;
}

bool holds_shape(const MechanicsWorkspace& workspace, const Eigen::VectorXd& r) {
  return !workspace.evaluated_phase && workspace.evaluated_shape.size() == r.size() &&
         workspace.evaluated_shape == r;
}

bool tips_over(const Model& model, const MechanicsWorkspace& workspace) {
  if (model.limbs.empty()) return false;
  return tips_over(model.limbs, workspace.body, workspace.contacts.groups[1].position,
                   workspace.contact);
}

}  // namespace undulate::mechanics
