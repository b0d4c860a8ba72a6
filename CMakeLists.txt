cmake_minimum_required(VERSION 3.25)
project(undulate VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UNDULATE_WERROR "Treat compiler warnings as errors" OFF)
option(UNDULATE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UNDULATE_BUILD_TESTS "Build the test suite" ON)
option(UNDULATE_BUILD_BENCH "Build the benchmarks" ON)
option(UNDULATE_BUILD_PYTHON "Build the Python package (python/) when Python and pybind11 are found" ON)

# The libraries are static; the Python module links them into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(dragonbox 1.1 REQUIRED)  # shortest round-trip digits (libdragonbox-dev), io/results.cpp
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED)
find_package(NLopt 2.7 REQUIRED)  # NLopt::nlopt, the gait optimiser (Debian's libnlopt-cxx-dev)
find_package(MPI REQUIRED COMPONENTS C)  # MPI::MPI_C, `mpirun undulate sweep|batch` (libopenmpi-dev)

# Compile options shared by every undulate target.
add_library(undulate_options INTERFACE)
target_compile_options(undulate_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion
                                                  # GCC 12 false positive in std::string (GCC bug 105329)
                                                  -Wno-restrict)
# Complex products inline, without C99's recovery of an infinite result from NaN parts (a call
# to __muldc3 for each product that comes out NaN, checked on every one): the FFTs of the field's
# Helmholtz-Hodge decomposition, whose inputs are finite, 0.95x the time; the same bits for finite
# numbers. Fortran's rules rather than -fcx-limited-range: a complex division keeps its range
# reduction. GCC only (Clang has no such flag). Every file, because kissfft's template functions
# are one copy for the whole program (docs/performance.md ¹⁹).
target_compile_options(undulate_options INTERFACE $<$<CXX_COMPILER_ID:GNU>:-fcx-fortran-rules>)
if(UNDULATE_WERROR)
  target_compile_options(undulate_options INTERFACE -Werror)
endif()
if(UNDULATE_SANITIZE)
  target_compile_options(undulate_options INTERFACE -fsanitize=address,undefined
                                                    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(undulate_options INTERFACE -fsanitize=address,undefined)
endif()

set(UNDULATE_SCRIPTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/scripts")
set(UNDULATE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(UNDULATE_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian's Python, with numpy and matplotlib")

include(GNUInstallDirs)
# Where the executable's own shared libraries are installed (the MPI plugin, the thread placement:
# not for other projects), and that folder as seen from the installed executable's.
set(UNDULATE_PRIVATE_LIBDIR ${CMAKE_INSTALL_LIBDIR}/undulate)
file(RELATIVE_PATH UNDULATE_PRIVATE_LIBDIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/undulate)
add_subdirectory(src/undulate)

# `cmake --install`: the libraries, their headers and an exported CMake package, so that another
# project can `find_package(undulate)` and link undulate::mechanics_io etc. (tests/install).
include(CMakePackageConfigHelpers)
set(UNDULATE_LIBRARIES core io stats kinematics mechanics mechanics_io)
foreach(layer ${UNDULATE_LIBRARIES})
  set_target_properties(undulate_${layer} PROPERTIES EXPORT_NAME ${layer})
  list(APPEND UNDULATE_LIBRARY_TARGETS undulate_${layer})
endforeach()
set_target_properties(undulate_options PROPERTIES EXPORT_NAME options)
install(TARGETS ${UNDULATE_LIBRARY_TARGETS} undulate_options EXPORT undulateTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS undulate_installed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY src/undulate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE PATTERN "parallel" EXCLUDE
        PATTERN "detail" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/src/undulate/core/generated/undulate/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/undulate/core)
install(EXPORT undulateTargets NAMESPACE undulate::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/undulate)
configure_package_config_file(cmake/undulateConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/undulateConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/undulate)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/undulateConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/undulateConfig.cmake
              ${PROJECT_BINARY_DIR}/undulateConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/undulate)

# The Python package: only with Debian's Python and pybind11, and not under the sanitizers (a
# module built with ASan cannot be loaded into an uninstrumented interpreter).
if(UNDULATE_BUILD_PYTHON AND NOT UNDULATE_SANITIZE)
  set(Python_EXECUTABLE "${UNDULATE_PYTHON}")
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "undulate: Python package not built (needs ${UNDULATE_PYTHON} with its "
                   "headers and pybind11-dev)")
  endif()
endif()

if(UNDULATE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

add_subdirectory(examples)

if(UNDULATE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
