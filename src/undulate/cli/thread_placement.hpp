#pragma once

#include <sched.h>

// Where the OpenMP team of the undulate executable starts (docs/performance.md, "The OpenMP
// team's start"). On a machine whose idle CPUs the kernel takes for busy (a paravirtualised guest
// reports a halted vCPU as preempted), a new thread is placed on its creator's CPU and waits
// there, often for milliseconds, before the other CPU takes it: the first parallel region of a
// process then starts 1-8 ms late. Threads that libgomp creates bound to places start on their
// own CPUs at once, but a binding that stays would pin concurrent processes to the same cores.
// So the team is placed only for its start:
//  1. libundulate_thread_placement.so's initialiser, which runs before libgomp reads the
//     environment (the executable lists it after libgomp, and the dynamic loader initialises
//     independent libraries in reverse order), sets OMP_PLACES (this CPU first, then the rest
//     of the process's CPUs) and OMP_PROC_BIND=true, unless the user set any of OMP_PROC_BIND,
//     OMP_PLACES or GOMP_CPU_AFFINITY, the process may run on one CPU only, or OMP_NUM_THREADS
//     is 1;
//  2. clear_thread_placement_variables(), first thing in main() while the process has one
//     thread, unsets both, so that no child process sees them;
//  3. release_thread_placement(), before a command's work (not for --help or --version), starts
//     the team and gives each of its threads the CPUs the process had.

/// Whether the initialiser placed the team; if so, `cpus` receives the process's CPUs before it.
/// Weak: a program without the library (the tests, linked to undulate::cli) leaves its team as
/// libgomp places it.
extern "C" bool undulate_thread_placement(cpu_set_t* cpus) __attribute__((weak));

namespace undulate::cli {

/// Unsets OMP_PLACES and OMP_PROC_BIND where the initialiser set them. Not thread-safe (unsetenv).
void clear_thread_placement_variables();

/// Starts the OpenMP team and frees each of its threads to run on any of the process's CPUs,
/// where the initialiser placed it; nothing where it did not.
void release_thread_placement();

}  // namespace undulate::cli
