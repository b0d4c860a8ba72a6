// libundulate_thread_placement.so: the initialiser that places the undulate executable's OpenMP
// team for its start (thread_placement.hpp). No OpenMP here: a library that needed libgomp would
// be initialised after it.
#include "undulate/cli/thread_placement.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

cpu_set_t g_cpus;
bool g_placed = false;

bool set(const char* name) {
  return std::getenv(name) != nullptr;
}

// Nothing is placed where the user chose a binding, where there is one thread, or where the team
// may grow after its start (dynamic adjustment, nested teams: a thread libgomp creates later would
// stay bound, thread_placement.hpp).
bool leave_alone() {
  for (const char* name : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY", "OMP_DYNAMIC",
                           "OMP_NESTED", "OMP_MAX_ACTIVE_LEVELS"}) {
    if (set(name)) return true;
  }
  const char* threads = std::getenv("OMP_NUM_THREADS");
  return threads != nullptr &&
         (std::strtol(threads, nullptr, 10) == 1 || std::strchr(threads, ',') != nullptr);
}

__attribute__((constructor)) void place_openmp_team() {
  if (leave_alone()) return;
  if (sched_getaffinity(0, sizeof g_cpus, &g_cpus) != 0 || CPU_COUNT(&g_cpus) < 2) return;
  // The process's CPUs from this one on, wrapping round: processes (or ranks) that start on
  // different CPUs start their other threads on different CPUs too.
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &g_cpus)) cpus.push_back(cpu);
  }
  const int here = sched_getcpu();
  const auto first = std::find(cpus.begin(), cpus.end(), here);
  if (first != cpus.end()) std::rotate(cpus.begin(), first, cpus.end());
  std::string places;
  for (const int cpu : cpus) places += (places.empty() ? "{" : ",{") + std::to_string(cpu) + "}";
  if (setenv("OMP_PLACES", places.c_str(), 0) != 0) return;
  if (setenv("OMP_PROC_BIND", "true", 0) != 0) {
    unsetenv("OMP_PLACES");
    return;
  }
  g_placed = true;
}

}  // namespace

extern "C" bool undulate_thread_placement(cpu_set_t* cpus) {
  if (g_placed) *cpus = g_cpus;
  return g_placed;
}
