#pragma once

#include <optional>

#include <vector>

#include <nlohmann/json.hpp>

#include "undulate/io/results.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"

/// JSON and CSV forms of mechanics results.
namespace undulate::mechanics_io {

using mechanics::Field;
using mechanics::FourierGait;
using mechanics::GaitDisplacement;
using mechanics::GaitOptions;
using mechanics::Model;

/// Conventions recorded with every mechanics result (science.md §1).
nlohmann::json conventions_json();

/// Solver statistics: solves, mean and max iterations, fallbacks, failures, worst residual, and
/// the vector copy the nonlinear laws ran in (mechanics/vector_isa.hpp).
nlohmann::json solver_stats_json(const mechanics::SolverStats& stats);

/// The model's limbs: legs (girdle, side, length), contact rule and width, γ, foot law, belly
/// width; null for a limbless model.
nlohmann::json limbs_json(const Model& model);

/// field.csv columns: r1, r2, A_x1 … A_theta2, H_x, H_y, H_theta, then dA and bracket parts and the
/// linearity error, with legs contact_<leg> per leg and tipover (0/1), and collision (0/1, the
/// body crossing itself); units follow the model's shape unit.
std::vector<io::Column> field_columns(const Model& model);
/// Fills field.csv's row r, point r of `field` (io::write_csv's row filler; both must outlive it).
io::CsvRowFiller field_row_filler(const Model& model, const Field& field);
/// field.json body: grid, solver statistics, worst linearity error, column units.
nlohmann::json field_summary(const Model& model, const Field& field);
/// The largest relative change of H between a field's resolution and the refined one above which
/// its maps are reported as not converged (issue 14's 2 %).
inline constexpr double kDiscretisationTolerance = 0.02;
/// field.json "discretisation": the convergence diagnostic, or why there is none (a link chain).
nlohmann::json discretisation_summary(const std::optional<mechanics::DiscretisationError>& error);

/// gait.json body: displacement.{exact,linear,stokes} (x, y, theta), gaps, speed, solver stats.
nlohmann::json gait_summary(const Model& model, const FourierGait& gait, const GaitOptions& options,
                            const GaitDisplacement& result);

/// The loop sampled at `samples` + 1 phases, for plots: columns phi, r1, r2, …, and with legs
/// contact_<leg> per leg and tipover.
std::vector<io::Column> loop_columns(const Model& model);
std::vector<std::vector<double>> loop_rows(const Model& model, const FourierGait& gait,
                                           int samples);

}  // namespace undulate::mechanics_io
