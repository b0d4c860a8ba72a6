// The OpenMP team's placement for its start (cli/thread_placement.hpp), in a program linked as the
// undulate executable is: libgomp read the initialiser's variables (so the initialiser ran
// first), the main thread is free again before the team starts, the team started with each
// thread on a CPU of its own, the variables are gone before any child could see them, and every
// thread is then free to run on all the process's CPUs. Nothing is placed where the environment
// the process started with asks for a binding, one thread or a team that may grow, or where it
// may run on one CPU only. Usage: thread_placement_test placed|unplaced; CTest runs it bare and
// with OMP_PROC_BIND=false, OMP_NUM_THREADS=1 and OMP_DYNAMIC=true.
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/expectations.hpp"
#include "undulate/cli/thread_placement.hpp"

namespace {

undulate::testing::Expectations expect;

// The environment the process started with (setenv does not change /proc/self/environ).
std::map<std::string, std::string> initial_environment() {
  std::ifstream in("/proc/self/environ", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::map<std::string, std::string> variables;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\0', at), text.size());
    const std::string entry = text.substr(at, end - at);
    const std::size_t equals = entry.find('=');
    if (equals != std::string::npos) variables[entry.substr(0, equals)] = entry.substr(equals + 1);
    at = end + 1;
  }
  return variables;
}

// Whether that environment leaves the team alone (thread_placement.hpp's list).
bool leaves_alone(const std::map<std::string, std::string>& environment) {
  for (const char* name : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY", "OMP_DYNAMIC",
                           "OMP_NESTED", "OMP_MAX_ACTIVE_LEVELS"}) {
    if (environment.count(name) > 0) return true;
  }
  const auto threads = environment.find("OMP_NUM_THREADS");
  return threads != environment.end() && (std::strtol(threads->second.c_str(), nullptr, 10) == 1 ||
                                          threads->second.find(',') != std::string::npos);
}

// Each team thread's CPUs.
std::vector<cpu_set_t> team_cpus() {
  std::vector<cpu_set_t> cpus(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  sched_getaffinity(0, sizeof(cpu_set_t), &cpus[static_cast<std::size_t>(omp_get_thread_num())]);
  return cpus;
}

}  // namespace

int main(int argc, char** argv) {
  const auto environment = initial_environment();
  cpu_set_t process;
  const bool placed = undulate_thread_placement(&process);
  undulate::cli::release_main_thread();
  cpu_set_t main_cpus;
  sched_getaffinity(0, sizeof main_cpus, &main_cpus);
  const bool want = argc > 1 && std::string(argv[1]) == "placed" && !leaves_alone(environment) &&
                    CPU_COUNT(&main_cpus) >= 2;
  expect(placed == want, std::string("placed: ") + (placed ? "yes" : "no"));
  if (!placed) {
    // What the user set stays as it was; nothing was added.
    for (const char* name : {"OMP_PLACES", "OMP_PROC_BIND"}) {
      const char* now = std::getenv(name);
      const auto before = environment.find(name);
      expect(before == environment.end() ? now == nullptr : now != nullptr && before->second == now,
             std::string(name) + " changed though nothing was placed");
    }
    bool ran = false;
    undulate::cli::release_thread_team([&ran] { ran = true; });
    expect(ran, "release_thread_team did not run its work");
    return expect.failures() > 0 ? 1 : 0;
  }
  expect(omp_get_proc_bind() != omp_proc_bind_false,
         "libgomp did not read OMP_PROC_BIND: its initialiser ran before the placement's");
  expect(std::getenv("OMP_PLACES") == nullptr && std::getenv("OMP_PROC_BIND") == nullptr,
         "the variables are still set");
  expect(CPU_EQUAL(&main_cpus, &process), "the main thread is still bound after its release");

  // As started: each other thread on one CPU, a different one for each while CPUs last (the
  // places wrap round past the last CPU, the main thread's first).
  const std::vector<cpu_set_t> started = team_cpus();
  std::set<int> distinct;
  for (std::size_t t = 1; t < started.size(); ++t) {
    expect(CPU_COUNT(&started[t]) == 1, "a thread started on more than one CPU");
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &started[t])) distinct.insert(cpu);
    }
  }
  const auto others = static_cast<int>(started.size()) - 1;
  expect(static_cast<int>(distinct.size()) == std::min(others, CPU_COUNT(&process)),
         "the other threads started on " + std::to_string(distinct.size()) + " CPUs");

  // The calling thread's work runs while the team starts, on that thread; what it throws comes
  // back once the team has started.
  const auto caller = std::this_thread::get_id();
  bool on_caller = false;
  undulate::cli::release_thread_team([&] { on_caller = std::this_thread::get_id() == caller; });
  expect(on_caller, "release_thread_team ran its work off the calling thread");
  try {
    undulate::cli::release_thread_team([] { throw std::runtime_error("meanwhile"); });
    expect(false, "release_thread_team swallowed its work's exception");
  } catch (const std::runtime_error& error) {
    expect(std::string(error.what()) == "meanwhile", "another exception came back");
  }
  for (int round = 0; round < 2; ++round) {
    for (const cpu_set_t& cpus : team_cpus()) {
      expect(CPU_EQUAL(&cpus, &process), "a thread is still bound after the release");
    }
  }
  return expect.failures() > 0 ? 1 : 0;
}
