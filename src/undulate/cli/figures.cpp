#include "undulate/cli/figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"

namespace undulate::cli {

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
  const pid_t child = ::fork();
  if (child < 0) throw ComputationError("figures: cannot start " + std::string(kPython));
  if (child == 0) {
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw ComputationError("figures: " + path + " failed (exit status " +
                           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                           "); needs Debian's python3-matplotlib");
  }
}

}  // namespace undulate::cli
