#pragma once

#include <memory>
#include <string>

#include "undulate/io/task_runner.hpp"

/// Running one command over the ranks of an MPI job (docs/parallel.md).
namespace undulate::parallel {

namespace detail {
class MpiTasks;
}

/// This process's place in an MPI job. Started by mpirun or srun (an OpenMPI, PMIx or PMI
/// environment), it joins the job (MPI_THREAD_SERIALIZED) and tasks() spread the tasks of a run
/// over the ranks: the first rank hands out one task at a time to whichever thread of any rank
/// asks (dynamic load balancing, its own threads included) and collects every result; each rank
/// evaluates on its OpenMP threads. Started alone, it never calls MPI, nor loads it: a job of one
/// process whose tasks() are io::local_tasks(). MPI lives in the plugin libundulate_mpi.so,
/// loaded when mpirun or srun started the process.
class Job {
 public:
  /// InputError when the plugin cannot be loaded; aborts the job with a one-line error when the
  /// MPI library lacks MPI_THREAD_SERIALIZED.
  Job();
  ~Job();
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  const io::TaskRunner& tasks() const;

  /// Ends the job; every rank calls it once with its exit code and, off the first rank, its
  /// one-line error. The first rank waits for every rank (stopping any still asking for tasks),
  /// prints the first other rank's error when its own code is 0, and the job's code (the first
  /// rank's when non-zero, else the first failing rank's) is returned on every rank.
  int finish(int code, const std::string& error);

 private:
  int rank_ = 0;
  int size_ = 1;
  std::unique_ptr<detail::MpiTasks> mpi_;
};

}  // namespace undulate::parallel
