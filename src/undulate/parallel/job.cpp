#include "undulate/parallel/job.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "undulate/core/error.hpp"
#include "undulate/core/runtime_library.hpp"
#include "undulate/parallel/detail/mpi_job.hpp"

namespace undulate::parallel {
namespace detail {

// The executable's side of the plugin's C interface (detail/mpi_job.hpp): a TaskRunner over the
// plugin's functions, whose callbacks keep what evaluate and deliver throw.
class MpiTasks final : public io::TaskRunner {
 public:
  explicit MpiTasks(UndulateMpiJob* job) : job_(job) {}
  ~MpiTasks() override { job_->leave(job_->job); }
  MpiTasks(const MpiTasks&) = delete;
  MpiTasks& operator=(const MpiTasks&) = delete;

  int rank() const { return job_->rank; }
  int size() const { return job_->size; }
  int finish(int code, const std::string& error) {
    return job_->finish(job_->job, code, error.c_str());
  }

  bool collects() const override { return job_->rank == 0; }

  void run(std::size_t count, const std::vector<bool>& skip, const Evaluate& evaluate,
           const Deliver& deliver) const override {
    Run run(evaluate, deliver);
    const std::vector<unsigned char> skipped(skip.begin(), skip.end());
    UndulateMpiBytes message{};
    const UndulateMpiRunEnd end =
        job_->run(job_->job, count, skipped.empty() ? nullptr : skipped.data(), evaluate_task,
                  deliver_task, &run, &message);
    if (end == kUndulateMpiRunFailed) {
      throw ComputationError(std::string(message.data, message.size));
    }
    // Off the first rank a failed task is that rank's message to it, not this run's end.
    if (end == kUndulateMpiRunStopped) {
      UNDULATE_ASSERT(run.error != nullptr, "the MPI run stopped without a failure");
      std::rethrow_exception(run.error);
    }
  }

 private:
  struct Run {
    Run(const Evaluate& evaluate_task, const Deliver& deliver_task)
        : evaluate(evaluate_task), deliver(deliver_task) {}
    const Evaluate& evaluate;
    const Deliver& deliver;
    std::mutex mutex;
    std::exception_ptr error;  // the first failure

    void keep(std::exception_ptr failure) {
      std::lock_guard lock(mutex);
      if (!error) error = std::move(failure);
    }
  };

  // The callbacks let nothing through the C interface (noexcept: a failure to report one is
  // std::terminate here, not in the plugin).
  static int evaluate_task(void* context, std::size_t index, UndulateMpiBytes* result) noexcept {
    Run& run = *static_cast<Run*>(context);
    thread_local std::string bytes;  // lent until this thread's next call
    int failed = 1;
    const auto lend = [](const char* text) {
      try {
        bytes = text;
      } catch (...) {
        bytes.clear();
      }
    };
    try {
      bytes = run.evaluate(index);
      failed = 0;
    } catch (const std::exception& error) {
      run.keep(std::current_exception());
      lend(error.what());
    } catch (...) {
      run.keep(std::current_exception());
      lend("unknown exception");
    }
    *result = {bytes.data(), bytes.size()};
    return failed;
  }

  static int deliver_task(void* context, std::size_t index, const char* data,
                          std::size_t size) noexcept {
    Run& run = *static_cast<Run*>(context);
    try {
      run.deliver(index, std::string(data, size));
      return 0;
    } catch (...) {
      run.keep(std::current_exception());
      return 1;
    }
  }

  UndulateMpiJob* job_;
};

}  // namespace detail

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

// The plugin's job for this rank. Its symbols global: OpenMPI's own components, which it loads in
// turn, resolve the library's symbols through them.
UndulateMpiJob* join_job() {
  const std::filesystem::path path = plugin_path();
  std::string error;
  const auto plugin = RuntimeLibrary::open(path.string(), true, error);
  if (!plugin) {
    throw InputError("started by mpirun or srun, but undulate's MPI plugin could not be loaded: " +
                     error);
  }
  auto* join = plugin->find<UndulateMpiJoin*>(detail::kJoinJob);
  if (join == nullptr) {
    throw InputError(path.string() + ": not this undulate's MPI plugin (no " + detail::kJoinJob +
                     ")");
  }
  UndulateMpiBytes message{};
  UndulateMpiJob* job = join(&message);
  if (job == nullptr) {
    throw InputError("cannot join the MPI job: " + std::string(message.data, message.size));
  }
  return job;
}

}  // namespace

Job::Job() {
  if (!launched_by_mpi()) return;
  mpi_ = std::make_unique<detail::MpiTasks>(join_job());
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
