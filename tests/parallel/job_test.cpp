// The task protocol of undulate::parallel::Job under mpirun (tests/cli/mpi_test.sh runs it on 2
// and 3 ranks): every task delivered once on rank 0 from several ranks; an exception on another
// rank's evaluation, and one from rank 0's deliver, stop the run without a hang; a rank that
// runs ahead into the next run while rank 0 waits for a slower one takes only that run's tasks;
// a rank that leaves before a run is left out of it, and its code and line end the job.
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "support/expectations.hpp"
#include "undulate/core/error.hpp"
#include "undulate/parallel/job.hpp"

namespace {

undulate::testing::Expectations expect;

// Rank 0's own threads take longer, so that the other ranks surely ask for tasks even when the
// machine is busy.
void nap(bool root) {
  std::this_thread::sleep_for(std::chrono::milliseconds(root ? 25 : 5));
}

// A run of 12 tasks named `run` that delivers each task's result once, from this run; the last
// of 3 or more ranks is slow in it where `slow_last`. Returns how many tasks this rank evaluated.
int named_run(const undulate::parallel::Job& job, const std::string& run, bool slow_last) {
  const bool slow = slow_last && job.size() > 2 && job.rank() == job.size() - 1;
  std::size_t count = 0;
  std::atomic<int> evaluated = 0;
  try {
    job.tasks().run(
        12, {},
        [&](std::size_t) {
          if (slow) {
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
          } else {
            nap(job.root());
          }
          ++evaluated;
          return run;
        },
        [&](std::size_t, std::string r) {
          expect(r == run, run + ": a result of another run (" + r + ")");
          ++count;
        });
  } catch (const std::exception& e) {
    expect(false, run + ": " + e.what());
  }
  if (job.root()) expect(count == 12, run + ": every task delivered");
  return evaluated;
}

}  // namespace

// Usage: parallel_job_test [root-leaves-ahead]. The mode: rank 0 ends the job while another rank
// already asks in a run that rank 0 never makes (a request kept from the slow run before): it is
// stopped, no rank hangs, and every rank returns rank 0's code, 5.
int main(int argc, char** argv) {
  undulate::parallel::Job job;
  const auto& tasks = job.tasks();
  const std::string rank = std::to_string(job.rank());
  if (argc > 1 && std::string(argv[1]) == "root-leaves-ahead") {
    named_run(job, "the last rank slow", true);
    if (!job.root()) tasks.run(12, {}, [](std::size_t) { return std::string(); }, {});
    const int code = job.finish(job.root() ? 5 : 0, "");
    if (job.root()) std::cerr << "job_test: exit " << code << '\n';
    return expect.failures() > 0 ? 1 : code;
  }

  // Every task once, in any order, from more than one rank.
  std::map<std::size_t, std::string> results;
  tasks.run(
      40, {},
      [&](std::size_t i) {
        nap(job.root());
        return std::to_string(i * i) + "@" + rank;
      },
      [&](std::size_t i, std::string r) { expect(results.emplace(i, r).second, "twice"); });
  if (job.root()) {
    std::set<std::string> ranks;
    for (std::size_t i = 0; i < 40; ++i) {
      const std::string& r = results[i];
      expect(r.substr(0, r.find('@')) == std::to_string(i * i), "task " + std::to_string(i));
      ranks.insert(r.substr(r.find('@') + 1));
    }
    expect(results.size() == 40, "every task delivered");
    expect(ranks.size() == static_cast<std::size_t>(job.size()), "every rank took tasks");
  }

  // The last rank is slow, so that (on 3 ranks) rank 1 asks in the next run while rank 0 still
  // waits for the last: rank 1 must take part in that next run.
  named_run(job, "the last rank slow", true);
  const int evaluated = named_run(job, "the next run", false);
  if (job.size() > 2 && job.rank() == 1) {
    expect(evaluated > 0, "rank 1 took no task of the run after the slow one");
  }

  // Another rank's evaluation throws: rank 0 gets a ComputationError naming it. (Should rank 0's
  // threads have taken every task, on a machine too busy to run the others, nothing threw.)
  std::atomic<int> taken_by_root = 0;
  try {
    tasks.run(
        40, {},
        [&](std::size_t) -> std::string {
          nap(job.root());
          if (!job.root()) throw std::runtime_error("bad luck");
          ++taken_by_root;
          return "";
        },
        [](std::size_t, std::string) {});
    if (job.root() && taken_by_root == 40) {
      std::cerr << "note: rank 0 took all 40 tasks; the other ranks' exception was not tested\n";
    } else {
      expect(!job.root(), "an exception on another rank was not rethrown");
    }
  } catch (const undulate::ComputationError& e) {
    expect(std::string(e.what()).find(", task ") != std::string::npos &&
               std::string(e.what()).find(": bad luck") != std::string::npos,
           std::string("message: ") + e.what());
  }

  // Rank 0's deliver throws (a cancellation): rethrown there, the other ranks stop.
  int delivered = 0;
  try {
    tasks.run(
        40, {},
        [&](std::size_t) {
          nap(job.root());
          return std::string();
        },
        [&](std::size_t, std::string) {
          if (++delivered == 3) throw std::invalid_argument("cancelled");
        });
    expect(!job.root(), "deliver's exception was not rethrown");
  } catch (const std::invalid_argument&) {
    expect(delivered == 3, "no delivery after the exception");
  }

  // The last rank leaves before the run: the others do the work; its code ends the job.
  const bool leaves = job.size() > 1 && job.rank() == job.size() - 1;
  if (!leaves) {
    std::size_t count = 0;
    tasks.run(
        10, {},
        [&](std::size_t) {
          nap(job.root());
          return std::string();
        },
        [&](std::size_t, std::string) { ++count; });
    if (job.root()) expect(count == 10, "the remaining ranks did every task");
  }
  const int own_code = expect.failures() > 0 ? 1 : leaves ? 3 : 0;
  const int code = job.finish(own_code, leaves ? "left early" : "");
  if (job.root()) std::cerr << "job_test: exit " << code << '\n';
  return code;
}
