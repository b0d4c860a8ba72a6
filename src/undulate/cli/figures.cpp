#include "undulate/cli/figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <iostream>

#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"

namespace undulate::cli {
namespace {

// The last non-empty line of a script's stderr: its own one-line message (the scripts turn any
// exception into one), or the last line of whatever it printed.
std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const std::size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1,
                     end - (start == std::string::npos ? 0 : start + 1) + 1);
}

}  // namespace

void run_plot_script(const std::string& script, const std::vector<std::string>& arguments) {
  const std::string path = std::string(kScriptsDir) + "/" + script;
  if (!std::filesystem::is_regular_file(path)) {
    throw ComputationError("figures: plotting script " + path + " not found");
  }
  std::vector<std::string> argv_strings = {kPython, path};
  argv_strings.insert(argv_strings.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0)
    throw ComputationError("figures: cannot start " + std::string(kPython));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw ComputationError("figures: cannot start " + std::string(kPython));
  }
  if (child == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  std::string errors;
  char buffer[4096];
  for (ssize_t got; (got = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (errors.size() < (1u << 20)) errors.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    std::cerr << errors;  // the script's own warnings, if any
    return;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    throw ComputationError("figures: cannot run " + std::string(kPython) + " (not installed?)");
  }
  const std::string detail = last_line(errors);
  const std::string how = WIFSIGNALED(status)
                              ? "killed by signal " + std::to_string(WTERMSIG(status))
                              : "exit status " + std::to_string(WEXITSTATUS(status));
  throw ComputationError("figures: " + script + " failed (" + how + ")" +
                         (detail.empty() ? "" : ": " + detail));
}

void commit_with_figures(io::OutputSet& output, bool figures, const std::string& script,
                         const std::vector<std::string>& arguments) {
  if (figures) {
    const auto data = output.entries();
    try {
      run_plot_script(script, arguments);
    } catch (const ComputationError&) {
      output.keep_only(data);
      output.commit();
      throw;
    }
  }
  output.commit();
}

}  // namespace undulate::cli
