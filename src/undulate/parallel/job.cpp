#include "undulate/parallel/job.hpp"

#include <algorithm>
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

// Where `cmake --install` puts the plugin relative to the executable, where there is one; else,
// for an executable in the build tree (a test's included), where the build made it.
std::filesystem::path plugin_path() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return UNDULATE_MPI_PLUGIN_BUILT;
  const std::filesystem::path installed = executable.parent_path() / UNDULATE_MPI_PLUGIN_INSTALLED;
  const std::filesystem::path build = UNDULATE_BUILD_DIR;
  const bool in_build_tree =
      std::mismatch(build.begin(), build.end(), executable.begin(), executable.end()).first ==
      build.end();
  return in_build_tree && !std::filesystem::exists(installed, error) ? UNDULATE_MPI_PLUGIN_BUILT
                                                                     : installed;
}

// The plugin's MpiJob for this rank. Its symbols global: OpenMPI's own components, which it
// loads in turn, resolve the library's symbols through them.
detail::MpiJob* join_job() {
  const std::filesystem::path path = plugin_path();
  std::string error;
  const auto plugin = RuntimeLibrary::open(path.string(), true, error);
  if (!plugin) {
    throw InputError("started by mpirun or srun, but undulate's MPI plugin could not be loaded: " +
                     error);
  }
  auto* join = plugin->find<detail::JoinJob*>(detail::kJoinJob);
  if (join == nullptr) {
    throw InputError(path.string() + ": not this undulate's MPI plugin (no " + detail::kJoinJob +
                     ")");
  }
  return join();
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
