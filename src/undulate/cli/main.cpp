#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "undulate/cli/command.hpp"
#include "undulate/cli/thread_placement.hpp"
#include "undulate/parallel/job.hpp"

int main(int argc, char** argv) {
  undulate::cli::release_main_thread();
  // Under mpirun or srun every rank runs the same command line; alone, a job of one process.
  std::optional<undulate::parallel::Job> job;
  try {
    job.emplace();
  } catch (const std::exception& error) {  // the MPI plugin missing
    std::cerr << "undulate: error: " << error.what() << '\n';
    return 2;
  }
  std::string error;
  const int code = undulate::cli::run(argc, argv, {&job->tasks(), job->root(), &error});
  return job->finish(code, error);
}
