#include <omp.h>

#include <cstdlib>
#include <exception>

#include "undulate/cli/thread_placement.hpp"
#include "undulate/core/error.hpp"

namespace undulate::cli {
namespace {

bool placed(cpu_set_t& cpus) {
  return undulate_thread_placement != nullptr && undulate_thread_placement(&cpus);
}

}  // namespace

void release_main_thread() {
  cpu_set_t cpus;
  if (!placed(cpus)) return;
  unsetenv("OMP_PLACES");
  unsetenv("OMP_PROC_BIND");
  sched_setaffinity(0, sizeof cpus, &cpus);  // 0: the calling thread
}

void release_thread_team(const std::function<void()>& meanwhile) {
  cpu_set_t cpus;
  if (!placed(cpus)) {
    meanwhile();
    return;
  }
  std::exception_ptr failure;
#pragma omp parallel
  {
    if (omp_get_thread_num() > 0) {
      sched_setaffinity(0, sizeof cpus, &cpus);
    } else {
      failure = failure_of(meanwhile);
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace undulate::cli
