#pragma once

#include <string>

#include "undulate/io/task_runner.hpp"

// The MPI side of parallel::Job. Only the plugin libundulate_mpi.so (mpi_job.cpp) links MPI; a
// Job loads it when mpirun or srun started the process (docs/parallel.md). Not installed.
namespace undulate::parallel::detail {

/// This rank's share of the job: its tasks (TaskRunner), its place, and its end (Job::finish).
class MpiJob : public io::TaskRunner {
 public:
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual int finish(int code, const std::string& error) = 0;
};

/// The plugin's entry point: joins the job (MPI_Init_thread with MPI_THREAD_SERIALIZED, aborting it
/// with one line if the library lacks that) and returns the rank's MpiJob, whose deletion leaves
/// MPI. Its name carries the project's version (UNDULATE_MPI_JOIN, parallel/CMakeLists.txt), so
/// that an executable never runs another version's plugin.
using JoinJob = MpiJob*();
#define UNDULATE_QUOTED(name) #name
#define UNDULATE_SYMBOL_NAME(name) UNDULATE_QUOTED(name)
inline constexpr const char* kJoinJob = UNDULATE_SYMBOL_NAME(UNDULATE_MPI_JOIN);

}  // namespace undulate::parallel::detail
