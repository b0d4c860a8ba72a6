#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace undulate::cli {

/// Runs one of the plotting scripts in scripts/ with Debian's Python (matplotlib); the script
/// writes PNGs atomically. ComputationError naming the script when it fails.
void run_plot_script(const std::string& script, const std::vector<std::string>& arguments);

}  // namespace undulate::cli
