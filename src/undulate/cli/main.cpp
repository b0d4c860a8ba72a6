#include <string>

#include "undulate/cli/command.hpp"
#include "undulate/parallel/job.hpp"

int main(int argc, char** argv) {
  // Under mpirun or srun every rank runs the same command line; alone, a job of one process.
  undulate::parallel::Job job;
  std::string error;
  const int code = undulate::cli::run(argc, argv, {&job.tasks(), job.root(), &error});
  return job.finish(code, error);
}
