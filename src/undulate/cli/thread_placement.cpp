// libundulate_thread_placement.so: the initialiser that places the undulate executable's OpenMP
// team for its start (thread_placement.hpp). No OpenMP here: a library that needed libgomp would
// be initialised after it.
#include "undulate/cli/thread_placement.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

namespace {

cpu_set_t g_cpus;
bool g_placed = false;

bool set(const char* name) {
  return std::getenv(name) != nullptr;
}

__attribute__((constructor)) void place_openmp_team() {
  if (set("OMP_PROC_BIND") || set("OMP_PLACES") || set("GOMP_CPU_AFFINITY")) return;
  const char* threads = std::getenv("OMP_NUM_THREADS");
  if (threads != nullptr && std::strcmp(threads, "1") == 0) return;
  if (sched_getaffinity(0, sizeof g_cpus, &g_cpus) != 0 || CPU_COUNT(&g_cpus) < 2) return;
  int here = sched_getcpu();
  if (here < 0 || here >= CPU_SETSIZE || !CPU_ISSET(here, &g_cpus)) here = -1;
  std::string places;
  const auto add = [&places](int cpu) {
    places += (places.empty() ? "{" : ",{") + std::to_string(cpu) + "}";
  };
  if (here >= 0) add(here);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (cpu != here && CPU_ISSET(cpu, &g_cpus)) add(cpu);
  }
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
