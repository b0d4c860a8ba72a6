#pragma once

#include <sched.h>

#include <functional>

// Where the OpenMP team of the undulate executable starts (docs/performance.md, ¹⁶). On some
// machines (the development VM, a paravirtualised guest: most likely its kernel takes the halted
// vCPU for busy) a new thread is placed on its creator's CPU and waits there, often for
// milliseconds, before the other CPU takes it: the first parallel region of a process then
// starts 1-8 ms late. Threads that libgomp creates bound to places start on their own CPUs at
// once, but a binding that stays would pin concurrent processes to the same cores. So the team
// is placed only for its start:
//  1. libundulate_thread_placement.so's initialiser, which runs before libgomp reads the
//     environment (the executable lists it after libgomp, and the dynamic loader initialises
//     independent libraries in reverse order), sets OMP_PLACES (this CPU, then the process's
//     others in turn, wrapping round) and OMP_PROC_BIND=true. It does nothing where the user set
//     OMP_PROC_BIND, OMP_PLACES or GOMP_CPU_AFFINITY, where the team could grow after its start
//     (OMP_DYNAMIC, OMP_NESTED, OMP_MAX_ACTIVE_LEVELS, a list in OMP_NUM_THREADS), where
//     OMP_NUM_THREADS is 1, or where the process may run on one CPU only;
//  2. release_main_thread(), first thing in main() while the process has one thread (before
//     MPI starts its own), unsets both and gives the main thread, which libgomp bound to the
//     first place, the CPUs the process had;
//  3. release_thread_team(), while the main thread reads the command line, starts the team and
//     gives each of its threads the same.
// libgomp keeps its places for the process's life: a thread it creates after the release, for a
// team larger than any before, starts bound and stays so. Hence no code of the executable may
// grow the team after the release (no OpenMP dynamic adjustment, no num_threads above the
// default, no nested teams). The executable needs the library at start: it is installed beside
// the MPI plugin, in lib/undulate/, and found there through the executable's RUNPATH.

/// Whether the initialiser placed the team; if so, `cpus` receives the process's CPUs before it.
/// Weak: a program without the library (the tests, linked to undulate::cli) leaves its team as
/// libgomp places it.
extern "C" bool undulate_thread_placement(cpu_set_t* cpus) __attribute__((weak));

namespace undulate::cli {

/// Unsets OMP_PLACES and OMP_PROC_BIND and frees the main thread, where the initialiser placed
/// the team. Not thread-safe (unsetenv).
void release_main_thread();

/// Starts the OpenMP team and frees each of its threads to run on any of the process's CPUs,
/// where the initialiser placed it, while the calling thread runs `meanwhile` (so that the
/// threads' start, a few tenths of a millisecond, costs no time of its own); where it did not,
/// only runs `meanwhile`. `meanwhile` runs inside the team's region: OpenMP in it would run on
/// its thread alone. What it throws is rethrown once the team has started.
void release_thread_team(const std::function<void()>& meanwhile);

}  // namespace undulate::cli
