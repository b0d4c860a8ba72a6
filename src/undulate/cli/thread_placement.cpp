// libundulate_thread_placement.so: the initialiser that places the undulate executable's OpenMP
// team for its start (thread_placement.hpp). No OpenMP here: a library that needed libgomp would
// be initialised after it. Nor the C++ runtime (the C library's functions only): the executable
// has its own copy linked in (cli/CMakeLists.txt), and this library must not bring another.
#include "undulate/cli/thread_placement.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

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
  static const char* const names[] = {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY",
                                      "OMP_DYNAMIC",   "OMP_NESTED", "OMP_MAX_ACTIVE_LEVELS"};
  for (const char* name : names) {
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
  static int cpus[CPU_SETSIZE];
  int count = 0;
  int first = 0;
  const int here = sched_getcpu();
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &g_cpus)) continue;
    if (cpu == here) first = count;
    cpus[count++] = cpu;
  }
  static char places[CPU_SETSIZE * 8];  // "{1023}," at most per CPU
  std::size_t length = 0;
  for (int k = 0; k < count; ++k) {
    const int written = std::snprintf(places + length, sizeof places - length, "%s{%d}",
                                      k > 0 ? "," : "", cpus[(first + k) % count]);
    if (written < 0 || static_cast<std::size_t>(written) >= sizeof places - length) return;
    length += static_cast<std::size_t>(written);
  }
  if (setenv("OMP_PLACES", places, 0) != 0) return;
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
