#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "undulate/io/results.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"

namespace undulate::mechanics {

/// Conventions recorded with every mechanics result (science.md §1).
nlohmann::json conventions_json();

/// field.csv columns: r1, r2, A_x1 … A_theta2, H_x, H_y, H_theta, then dA and bracket parts and the
/// linearity error; units follow the model's shape unit.
std::vector<io::Column> field_columns(const Model& model);
std::vector<std::vector<double>> field_rows(const Field& field);
/// field.json body: grid, solver statistics, worst linearity error, column units.
nlohmann::json field_summary(const Model& model, const Field& field);

/// gait.json body: displacement.{exact,linear,stokes} (x, y, theta), gaps, speed, solver stats.
nlohmann::json gait_summary(const Model& model, const FourierGait& gait, const GaitOptions& options,
                            const GaitDisplacement& result);

/// The loop sampled at `samples` phases, for plots: columns phi, r1, r2, ….
std::vector<io::Column> loop_columns(const Model& model);
std::vector<std::vector<double>> loop_rows(const FourierGait& gait, int samples);

}  // namespace undulate::mechanics
