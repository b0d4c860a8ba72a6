#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "undulate/mechanics/optimize.hpp"

/// Text and JSON forms of gait optimisation (`undulate optimize`, docs/mechanics.md "Optimal
/// gaits"): the family, fixed and freed parameters and amplitude bounds as text (the command
/// line's --family, --fix, --free and --amplitude), and optimize.json. Each parser's InputError
/// begins with the option's name and the text it could not read ("family spline: ...", "fix
/// psi=3: ...", "free q: ...", "amplitude 2:1: ..."), never a CLI flag; the CLI adds the dashes.
namespace undulate::mechanics_io {

/// `ellipse` or `fourier:K` (K from 1 to 10) into options.family and options.harmonics;
/// InputError "family TEXT: ...".
void parse_family(const std::string& text, mechanics::OptimizeOptions& options);

/// `KEY=VALUE`: fixes KEY, one of a, sigma, angle (degrees), cx, cy, or direction=cw|ccw;
/// InputError "fix TEXT: ..." naming the key.
void apply_fix(const std::string& text, mechanics::OptimizeOptions& options);

/// `KEY`: frees a parameter fixed by default (cx, cy, direction) or by an earlier apply_fix;
/// InputError "free KEY: ..." for an unknown key.
void apply_free(const std::string& key, mechanics::OptimizeOptions& options);

/// `MIN:MAX` into options.amplitude; InputError "amplitude TEXT: ...".
void parse_amplitude(const std::string& text, mechanics::OptimizeOptions& options);

/// The optimum as a gait SPEC that `undulate gait --gait` reads back: `ellipse:a=…,sigma=…,
/// angle=…,cx=…,cy=…,direction=…` or `fourier:c0=x;y,a1=x;y,b1=x;y,…`.
std::string optimum_spec(const mechanics::OptimizeOptions& options,
                         const mechanics::OptimizeSummary& summary);

/// optimize.json's body: `status` ("ok" or "failed"), `success` and `message` (on failure the
/// reason), the options (family, objective, bounds, fixed values, tolerances), the optimum
/// (parameters, σ/amplitude/orientation or coefficients, the objective, the exact and Stokes
/// displacements, the gait's full summary) and the history of every start.
nlohmann::json optimize_summary(const mechanics::Model& model,
                                const mechanics::OptimizeOptions& options,
                                const mechanics::OptimizeSummary& summary);

}  // namespace undulate::mechanics_io
