#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "undulate/io/results.hpp"
#include "undulate/io/task_runner.hpp"

namespace undulate::cli {

/// Settings shared by every subcommand.
struct GlobalOptions {
  bool quiet = false;
  /// The command line as typed, recorded in results.
  std::string command_line;
  /// Where sweeps, batches and fields run their points, trials and grid rows.
  const io::TaskRunner* tasks = &io::local_tasks();
  /// Whether this process reports: prints, writes the results (false on an MPI job's other ranks).
  bool root = true;
};

/// Where this process stands in a job (undulate/parallel): the tasks, whether it reports, and,
/// where it does not, the string that receives its one-line error instead of stderr.
struct Context {
  const io::TaskRunner* tasks = &io::local_tasks();
  bool root = true;
  std::string* error = nullptr;
};

/// A subcommand: `attach` adds its options to `app` and returns the action to run after parsing.
struct Command {
  std::string name;
  std::string description;
  std::function<std::function<void()>(CLI::App& app, const GlobalOptions& global)> attach;
  /// Whether every rank of an MPI job takes part (sweep, batch, field); other commands run on the
  /// first.
  bool distributed = false;
};

/// Every subcommand, registered in one place (command.cpp).
const std::vector<Command>& commands();

/// Builds the application; `action` receives the selected subcommand's action.
void build_app(CLI::App& app, GlobalOptions& global, std::function<void()>& action);

/// Runs undulate with argv; returns the exit code (0 ok, 1 computation failed, 2 bad input/usage).
/// Its one-line error names the command line's own overrides by their flag (name_set_flags).
int run(int argc, char** argv, const Context& context = {});

/// `message` with each of `overrides` (the --set values as typed) named by its flag: the library
/// calls an override "override KEY=VALUE" (io::ConfigDocument::set), the command line
/// "--set KEY=VALUE". Overrides the CLI made itself (--fps, a sweep's model keys) keep the
/// library's name.
std::string name_set_flags(std::string message, const std::vector<std::string>& overrides);

/// Makes the process's large arrays (a trial's tracks and fits, a field's points and its FFT
/// grids: tens of MB) come from one heap grown once, by 64 MiB, in transparent huge pages, and be
/// reused when freed. With glibc's defaults each array over 128 KiB is mmap'd, faulted in by
/// pages of 4 KiB (≈ 5 µs a fault on a VM) and unmapped again when freed (docs/performance.md).
/// The in-process form of GLIBC_TUNABLES=glibc.malloc.hugetlb=1 with a high mmap threshold and
/// top pad; it changes no result. Where the kernel gives no huge pages, madvise does nothing.
void grow_heap_in_huge_pages();

/// Runs `work` on this thread while another thread of the OpenMP team runs `beside` (after `work`,
/// on this thread, where the team has one): a command's serial steps beside its preparation of
/// what comes next. Both run inside the team's region, where OpenMP would run on one thread. The
/// first exception, `work`'s before `beside`'s, is rethrown once both have ended.
void run_beside(const std::function<void()>& work, const std::function<void()>& beside);

/// Options every model-taking subcommand shares: MODEL, --set, --out.
struct ModelArguments {
  std::string model;
  std::vector<std::string> overrides;
  std::string out;
};
void add_model_arguments(CLI::App& app, ModelArguments& arguments, const std::string& default_out);

// Subcommand factories (one file each).
Command field_command();
Command gait_command();
Command presets_command();
Command demo_command();
Command analyze_command();
Command batch_command();
Command sweep_command();
Command optimize_command();
Command paper_command();

}  // namespace undulate::cli
