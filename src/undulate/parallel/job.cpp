#include "undulate/parallel/job.hpp"

#include <array>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "undulate/core/error.hpp"
#include "undulate/core/runtime_library.hpp"
#include "undulate/parallel/detail/mpi_job.hpp"

namespace undulate::parallel {
namespace {

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

// Where `cmake --install` puts the plugin relative to the executable, else where the build made
// it (an executable in the build tree, a test's included).
std::array<std::filesystem::path, 2> plugin_candidates() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  return {
      error ? std::filesystem::path() : executable.parent_path() / UNDULATE_MPI_PLUGIN_INSTALLED,
      UNDULATE_MPI_PLUGIN_BUILT};
}

// The plugin's MpiJob for this rank. Its symbols global: OpenMPI's own components, which it
// loads in turn, resolve the library's symbols through them.
detail::MpiJob* join_job() {
  std::string tried;
  for (const std::filesystem::path& candidate : plugin_candidates()) {
    if (candidate.empty() || !std::filesystem::exists(candidate)) continue;
    std::string error;
    const auto plugin = RuntimeLibrary::open(candidate.string(), true, error);
    if (!plugin) {
      tried += (tried.empty() ? "" : "; ") + error;
      continue;
    }
    auto* join = plugin->find<detail::JoinJob*>(detail::kJoinJob);
    if (join == nullptr) {
      throw InputError(candidate.string() + ": not undulate's MPI plugin (no " + detail::kJoinJob +
                       ")");
    }
    return join();
  }
  throw InputError(
      "started by mpirun or srun, but undulate's MPI plugin libundulate_mpi.so could not be "
      "loaded (" +
      (tried.empty() ? "not found beside the executable or in the build tree" : tried) + ")");
}

}  // namespace

Job::Job() {
  if (!launched_by_mpi()) return;
  mpi_.reset(join_job());
  rank_ = mpi_->rank();
  size_ = mpi_->size();
}

Job::~Job() = default;

const io::TaskRunner& Job::tasks() const {
  if (size_ == 1) return io::local_tasks();
  return *mpi_;
}

int Job::finish(int code, const std::string& error) {
  if (size_ == 1) return code;
  return mpi_->finish(code, error);
}

}  // namespace undulate::parallel
