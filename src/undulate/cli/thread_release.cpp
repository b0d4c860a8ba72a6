#include <cstdlib>

#include "undulate/cli/thread_placement.hpp"

namespace undulate::cli {
namespace {

bool placed(cpu_set_t& cpus) {
  return undulate_thread_placement != nullptr && undulate_thread_placement(&cpus);
}

}  // namespace

void clear_thread_placement_variables() {
  cpu_set_t cpus;
  if (!placed(cpus)) return;
  unsetenv("OMP_PLACES");
  unsetenv("OMP_PROC_BIND");
}

void release_thread_placement() {
  cpu_set_t cpus;
  if (!placed(cpus)) return;
#pragma omp parallel
  sched_setaffinity(0, sizeof cpus, &cpus);  // 0: the calling thread
}

}  // namespace undulate::cli
