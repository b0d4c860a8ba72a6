add_library(undulate_cli command.cpp analyze_command.cpp batch_command.cpp field_command.cpp gait_command.cpp presets_command.cpp sweep_command.cpp
                         optimize_command.cpp paper_command.cpp
                         demo_command.cpp figures.cpp
                         mechanics_output.cpp thread_release.cpp)
add_library(undulate::cli ALIAS undulate_cli)
set_target_properties(undulate_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(undulate_cli PUBLIC undulate::mechanics_io undulate::kinematics undulate::stats undulate::io
                                          CLI11::CLI11
                                   PRIVATE undulate_options OpenMP::OpenMP_CXX)

# The OpenMP team's placement at the start (thread_placement.hpp), for GCC's libgomp: a library
# of its own, without OpenMP, whose initialiser runs before libgomp's because the executable names
# it after libgomp (the dynamic loader initialises libraries that do not depend on each other in
# the reverse of their order; tests/cli/cli_test.sh checks the order). Without it (another
# compiler's OpenMP) the team starts where the runtime puts it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_library(undulate_thread_placement SHARED thread_placement.cpp)
  target_link_libraries(undulate_thread_placement PRIVATE undulate_options)
  # Without the C++ runtime (thread_placement.cpp): nothing of it needed, and no libstdc++.so.
  target_compile_options(undulate_thread_placement PRIVATE -fno-exceptions -fno-rtti)
  target_link_options(undulate_thread_placement PRIVATE LINKER:--as-needed)
  target_include_directories(undulate_thread_placement PRIVATE ${PROJECT_SOURCE_DIR}/src)
  set_target_properties(undulate_thread_placement PROPERTIES
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS undulate_thread_placement LIBRARY DESTINATION ${UNDULATE_PRIVATE_LIBDIR})
  set(thread_placement "-Wl,--push-state,--no-as-needed,-lgomp" undulate_thread_placement
                       "-Wl,--pop-state")
endif()

# The executable, linked twice: `undulate` for the build tree, beside its libraries, and
# `undulate_installed` for `cmake --install` (bin/undulate, its libraries in lib/undulate/). Each
# has the one run path it needs, set when it is linked: CMake would otherwise edit the build
# tree's path at the install, and pads it for that with an empty entry, which the dynamic loader
# reads as the current folder (it searched it for libgomp, libm and libc at every start; a search
# of both folders costs as much, docs/performance.md ²⁰).
#
# The C++ runtime (libstdc++, libgcc) linked in with GCC: loading libstdc++.so and binding its
# symbols takes about 0.9 ms of every process's start (docs/performance.md). No library the
# executable loads at its start needs the shared runtime (toml++ is compiled into undulate_io,
# the thread placement library uses the C library alone); the MPI plugin, opened under mpirun,
# keeps libstdc++.so, and its interface is C (parallel/detail/mpi_job.hpp): no C++ object or
# exception crosses between the two runtimes. Not under the sanitizers, which interpose the
# runtime's allocation and exception functions. With it, the executable is not position-
# independent (-no-pie): its code and tables have addresses fixed when it is linked, so the
# dynamic loader has none of its 4,500 relative relocations to apply and no pages of its tables
# to copy (0.2 ms of every start, 0.98x the viscous field's whole process, docs/performance.md
# ¹⁹). The libraries, heap and stack are still placed at random addresses.
foreach(executable undulate undulate_installed)
  add_executable(${executable} main.cpp)
  target_link_libraries(${executable} PRIVATE ${thread_placement} undulate::cli
                                              undulate::parallel undulate_options)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT UNDULATE_SANITIZE)
    target_link_options(${executable} PRIVATE -static-libstdc++ -static-libgcc -no-pie)
  endif()
endforeach()
# Both keep the folders of libraries they link from outside the system's (none with Debian's).
# for_install/undulate does not run where it is built: its libraries are not in ../lib/undulate.
set_target_properties(undulate undulate_installed PROPERTIES BUILD_WITH_INSTALL_RPATH ON
                      INSTALL_RPATH_USE_LINK_PATH ON)
set_target_properties(undulate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN")
set_target_properties(undulate_installed PROPERTIES OUTPUT_NAME undulate
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/for_install
                      INSTALL_RPATH "$ORIGIN/${UNDULATE_PRIVATE_LIBDIR_FROM_BIN}")
