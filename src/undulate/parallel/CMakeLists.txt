# The MPI glue: undulate::parallel (docs/parallel.md). Only the CLI links it; the libraries below
# it run their tasks through io::TaskRunner and know nothing of MPI.
add_library(undulate_parallel job.cpp)
add_library(undulate::parallel ALIAS undulate_parallel)
target_link_libraries(undulate_parallel PUBLIC undulate::io
                                        PRIVATE undulate_options MPI::MPI_C OpenMP::OpenMP_CXX)
# The C API from C++: without OpenMPI's (and MPICH's) deprecated C++ bindings.
target_compile_definitions(undulate_parallel PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
