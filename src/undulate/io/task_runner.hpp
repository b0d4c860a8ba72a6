#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace undulate::io {

/// How a run spreads independent tasks 0 … count−1 (sweep points, batch trials): over this
/// process's OpenMP threads (local_tasks()), or over the ranks of an MPI job (undulate/parallel).
/// A task's result travels as bytes (io/bytes.hpp), so the results are the same bit for bit
/// wherever a task ran.
class TaskRunner {
 public:
  using Evaluate = std::function<std::string(std::size_t index)>;
  using Deliver = std::function<void(std::size_t index, std::string result)>;

  virtual ~TaskRunner() = default;

  /// Whether this process receives the results: false on the other ranks of an MPI job, which only
  /// evaluate the tasks that the first rank hands them.
  virtual bool collects() const = 0;

  /// Evaluates every task whose `skip` entry is false (`skip` empty: none skipped; only the
  /// collecting process's `skip` counts) and calls `deliver` once per task in the collecting
  /// process, one call at a time, in no set order. `evaluate` is called concurrently and reports
  /// its task's own failure in its result; an exception from it, or from `deliver` (e.g. a
  /// cancellation), stops the run: no further task starts, and it is rethrown once every task
  /// under way has ended (from another rank: as a ComputationError naming the rank).
  virtual void run(std::size_t count, const std::vector<bool>& skip, const Evaluate& evaluate,
                   const Deliver& deliver) const = 0;
};

/// The tasks on this process's OpenMP threads, dynamically scheduled; always collects.
const TaskRunner& local_tasks();

}  // namespace undulate::io
