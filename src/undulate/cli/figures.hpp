#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "undulate/io/output_set.hpp"

namespace undulate::cli {

/// Runs one of the plotting scripts in scripts/ with Debian's Python (matplotlib); the script
/// writes PNGs atomically. ComputationError naming the script when it fails.
void run_plot_script(const std::string& script, const std::vector<std::string>& arguments);

/// Commits a run's output set, with figures when asked: they are drawn in the staging folder and
/// committed with the data; a failing script still commits the data (without partial figures)
/// and rethrows its ComputationError (exit 1).
void commit_with_figures(io::OutputSet& output, bool figures, const std::string& script,
                         const std::vector<std::string>& arguments);

}  // namespace undulate::cli
