#pragma once

#include <cstddef>

// The MPI side of parallel::Job. Only the plugin libundulate_mpi.so (mpi_job.cpp) links MPI; a
// Job loads it when mpirun or srun started the process (docs/parallel.md). Not installed.
//
// The interface is C linkage over standard-layout types and function pointers: the executable
// links its C++ runtime in (docs/performance.md ¹⁸) and the plugin uses libstdc++.so, so no C++
// object, allocation or exception crosses it. Each side catches its own exceptions and reports
// them by return value; bytes are lent, never handed over.
extern "C" {

/// Bytes lent by the side that returns them, valid until that side's next call on the thread.
struct UndulateMpiBytes {
  const char* data;
  std::size_t size;
};

/// The executable's evaluation of task `index` (called concurrently): 0 with `*result` its
/// result, or nonzero with `*result` the failure's one-line message. Rank 0 stops the run at a
/// failure (the executable keeps what it threw); another rank sends the message to rank 0.
using UndulateMpiEvaluate = int(void* context, std::size_t index, UndulateMpiBytes* result);

/// The executable's delivery of task `index`'s result on rank 0 (one call at a time): 0, or
/// nonzero to stop the run (the executable keeps what it threw).
using UndulateMpiDeliver = int(void* context, std::size_t index, const char* data,
                               std::size_t size);

/// How a run ended.
enum UndulateMpiRunEnd : int {
  kUndulateMpiRunDone = 0,
  kUndulateMpiRunStopped = 1,  ///< the executable's evaluate or deliver failed first
  kUndulateMpiRunFailed = 2,   ///< another rank failed first, or the plugin itself: `*message`
};

/// This rank's share of the job, as functions of `job`.
struct UndulateMpiJob {
  void* job;
  int rank;
  int size;
  /// io::TaskRunner::run: tasks 0..count-1 but those whose `skip` byte is nonzero (`skip` null:
  /// none); only rank 0's `skip` counts, and only rank 0 delivers.
  UndulateMpiRunEnd (*run)(void* job, std::size_t count, const unsigned char* skip,
                           UndulateMpiEvaluate* evaluate, UndulateMpiDeliver* deliver,
                           void* context, UndulateMpiBytes* message);
  /// Job::finish: this rank's exit code and one-line error (NUL-terminated, may be empty) in; the
  /// job's exit code out.
  int (*finish)(void* job, int code, const char* error);
  /// Leaves MPI and frees `job`.
  void (*leave)(void* job);
};

/// The plugin's entry point: joins the job (MPI_Init_thread with MPI_THREAD_SERIALIZED, aborting
/// it with one line if the library lacks that) and returns the rank's job, or null with
/// `*message` why. Its name carries the project's version (UNDULATE_MPI_JOIN,
/// parallel/CMakeLists.txt), so that an executable never runs another version's plugin.
using UndulateMpiJoin = UndulateMpiJob*(UndulateMpiBytes* message);
}

namespace undulate::parallel::detail {
#define UNDULATE_QUOTED(name) #name
#define UNDULATE_SYMBOL_NAME(name) UNDULATE_QUOTED(name)
inline constexpr const char* kJoinJob = UNDULATE_SYMBOL_NAME(UNDULATE_MPI_JOIN);
}  // namespace undulate::parallel::detail
