// The OpenMP team's placement for its start (cli/thread_placement.hpp), in a program linked as the
// undulate executable is: libgomp read the initialiser's variables (so the initialiser ran
// first), the team started with each thread on a CPU of its own, the variables are gone before
// any child could see them, and every thread is then free to run on all the process's CPUs.
// Usage: thread_placement_test placed|unplaced; CTest runs it bare (placed on a machine of two or
// more CPUs), with OMP_PROC_BIND=false and with OMP_NUM_THREADS=1 (both unplaced).
#include <omp.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "support/expectations.hpp"
#include "undulate/cli/thread_placement.hpp"

namespace {

undulate::testing::Expectations expect;

// Each team thread's CPUs.
std::vector<cpu_set_t> team_cpus() {
  std::vector<cpu_set_t> cpus(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  sched_getaffinity(0, sizeof(cpu_set_t), &cpus[static_cast<std::size_t>(omp_get_thread_num())]);
  return cpus;
}

}  // namespace

int main(int argc, char** argv) {
  const bool several_cpus = sysconf(_SC_NPROCESSORS_ONLN) >= 2;
  const bool want = argc > 1 && std::string(argv[1]) == "placed" && several_cpus;
  cpu_set_t process;
  const bool placed = undulate_thread_placement(&process);
  expect(placed == want, std::string("placed: ") + (placed ? "yes" : "no"));
  if (!placed) {
    // What the user set stays as it was; nothing was added.
    expect(std::getenv("OMP_PLACES") == nullptr, "OMP_PLACES set though not placed");
    undulate::cli::clear_thread_placement_variables();
    undulate::cli::release_thread_placement();
    if (const char* bind = std::getenv("OMP_PROC_BIND")) {
      expect(std::string(bind) == "false", "the user's OMP_PROC_BIND changed");
    }
    return expect.failures() > 0 ? 1 : 0;
  }
  expect(std::getenv("OMP_PLACES") != nullptr && std::getenv("OMP_PROC_BIND") != nullptr,
         "the variables are not set");
  expect(omp_get_proc_bind() != omp_proc_bind_false,
         "libgomp did not read OMP_PROC_BIND: its initialiser ran before the placement's");
  undulate::cli::clear_thread_placement_variables();
  expect(std::getenv("OMP_PLACES") == nullptr && std::getenv("OMP_PROC_BIND") == nullptr,
         "the variables are still set");

  // As started: one CPU per thread, a different one for each while CPUs last.
  const std::vector<cpu_set_t> started = team_cpus();
  std::set<int> distinct;
  for (const cpu_set_t& cpus : started) {
    expect(CPU_COUNT(&cpus) == 1, "a thread started on more than one CPU");
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &cpus)) distinct.insert(cpu);
    }
  }
  const auto threads = static_cast<int>(started.size());
  expect(static_cast<int>(distinct.size()) == std::min(threads, CPU_COUNT(&process)),
         "threads started on " + std::to_string(distinct.size()) + " CPUs");

  undulate::cli::release_thread_placement();
  for (const cpu_set_t& cpus : team_cpus()) {
    expect(CPU_EQUAL(&cpus, &process), "a thread is still bound after the release");
  }
  return expect.failures() > 0 ? 1 : 0;
}
