# The MPI glue: undulate::parallel (docs/parallel.md). Only the CLI links it; the libraries below
# it run their tasks through io::TaskRunner and know nothing of MPI. MPI itself is in the plugin
# libundulate_mpi.so, which a Job loads only when mpirun or srun started the process: OpenMPI and
# the libraries it brings would otherwise cost every process about 1.5 ms of its start
# (docs/performance.md).
# The entry point's name carries the version (undulate_join_mpi_job_0_1_0), and it alone is
# exported: the plugin's copies of undulate::io and core stay its own.
string(REPLACE "." "_" plugin_version "${PROJECT_VERSION}")
set(plugin_join "undulate_join_mpi_job_${plugin_version}")
add_library(undulate_mpi MODULE mpi_job.cpp)
target_link_options(undulate_mpi PRIVATE
                    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mpi_plugin.map")
set_property(TARGET undulate_mpi APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/mpi_plugin.map)
target_link_libraries(undulate_mpi PRIVATE undulate::io undulate::core undulate_options MPI::MPI_C
                                           OpenMP::OpenMP_CXX)
# The C API from C++: without OpenMPI's (and MPICH's) deprecated C++ bindings.
target_compile_definitions(undulate_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX
                                                UNDULATE_MPI_JOIN=${plugin_join})
# Its run path, MPI's own folder where that is not a system one, set when it is linked (not
# edited at the install with an empty entry, the current folder: cli/CMakeLists.txt).
set_target_properties(undulate_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                      BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS undulate_mpi LIBRARY DESTINATION ${UNDULATE_PRIVATE_LIBDIR})

add_library(undulate_parallel job.cpp)
add_library(undulate::parallel ALIAS undulate_parallel)
add_dependencies(undulate_parallel undulate_mpi)
target_link_libraries(undulate_parallel PUBLIC undulate::io PRIVATE undulate_options)
# Where the build made the plugin (for an executable in the build tree), and where the installed
# executable finds it.
set(plugin_from_bin "${UNDULATE_PRIVATE_LIBDIR_FROM_BIN}/libundulate_mpi.so")
target_compile_definitions(undulate_parallel
                           PRIVATE UNDULATE_MPI_PLUGIN_INSTALLED="${plugin_from_bin}"
                                   UNDULATE_MPI_PLUGIN_BUILT="$<TARGET_FILE:undulate_mpi>"
                                   UNDULATE_BUILD_DIR="${PROJECT_BINARY_DIR}"
                                   UNDULATE_MPI_JOIN=${plugin_join})
