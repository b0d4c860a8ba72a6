#include "undulate/io/task_runner.hpp"

#include <atomic>
#include <exception>
#include <mutex>

namespace undulate::io {
namespace {

class LocalTasks final : public TaskRunner {
 public:
  bool collects() const override { return true; }

  void run(std::size_t count, const std::vector<bool>& skip, const Evaluate& evaluate,
           const Deliver& deliver) const override {
    std::mutex mutex;
    std::exception_ptr stopped;
    std::atomic<bool> stopping = false;
    const auto total = static_cast<long>(count);
#pragma omp parallel for schedule(dynamic, 1)
    for (long i = 0; i < total; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if ((!skip.empty() && skip[k]) || stopping.load(std::memory_order_relaxed)) continue;
      try {
        std::string result = evaluate(k);
        std::lock_guard lock(mutex);
        if (!stopped) deliver(k, std::move(result));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!stopped) stopped = std::current_exception();
        stopping = true;
      }
    }
    if (stopped) std::rethrow_exception(stopped);
  }
};

}  // namespace

const TaskRunner& local_tasks() {
  static const LocalTasks tasks;
  return tasks;
}

}  // namespace undulate::io
