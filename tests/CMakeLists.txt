include(GoogleTest)

function(undulate_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE undulate::cli GTest::gtest_main undulate_options)
  target_compile_definitions(${name} PRIVATE UNDULATE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data/real"
                                             UNDULATE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endfunction()

# One CTest test per GoogleTest test.
function(undulate_test name)
  undulate_test_executable(${name} ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

undulate_test(core_test core/se2_test.cpp core/lie_integrator_test.cpp core/error_test.cpp
              core/runtime_library_test.cpp)
undulate_test(io_test io/config_test.cpp io/results_test.cpp io/csv_reader_test.cpp io/tracks_test.cpp
              io/hostile_input_test.cpp io/output_set_test.cpp io/task_runner_test.cpp)
target_link_libraries(io_test PRIVATE HDF5::HDF5 OpenMP::OpenMP_CXX)
undulate_test(stats_test stats/hypothesis_test.cpp)
undulate_test(cli_unit_test cli/command_test.cpp)
target_link_libraries(cli_unit_test PRIVATE OpenMP::OpenMP_CXX)
undulate_test(fuzz_test io/fuzz_test.cpp)
undulate_test(kinematics_test kinematics/analysis_test.cpp kinematics/estimators_test.cpp
              kinematics/coordination_test.cpp kinematics/phase_test.cpp kinematics/batch_test.cpp
              kinematics/quality_test.cpp)
undulate_test(mechanics_test mechanics/body_test.cpp mechanics/force_law_test.cpp
              mechanics/solver_test.cpp mechanics/connection_test.cpp mechanics/gait_test.cpp
              mechanics/displacement_test.cpp mechanics/rft_test.cpp mechanics/contact_test.cpp
              mechanics/hodge_test.cpp mechanics/optimal_frame_test.cpp
              mechanics/entry_points_test.cpp mechanics/linear_connection_test.cpp)
# The optimiser's tests share one 101 x 101 field (GranularSerpenoid::SetUpTestSuite), so they run
# as one process: one field computed instead of one per test (minutes under the sanitizers).
undulate_test_executable(optimize_test mechanics/optimize_test.cpp)
add_test(NAME optimize_test COMMAND optimize_test)
set_tests_properties(optimize_test PROPERTIES TIMEOUT 1500)
undulate_test(mechanics_io_test mechanics_io/model_file_test.cpp mechanics_io/sweep_test.cpp
              mechanics_io/claims_test.cpp mechanics_io/field_tasks_test.cpp)

add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh
                               $<TARGET_FILE:undulate> ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli_test PROPERTIES TIMEOUT 600)
# The OpenMP team's placement for its start, linked as the executable is (src/undulate/cli); the
# placed run without the variables a CI image or an HPC module may set.
if(TARGET undulate_thread_placement)
  add_executable(thread_placement_test cli/thread_placement_test.cpp)
  target_link_libraries(thread_placement_test PRIVATE "-Wl,--push-state,--no-as-needed,-lgomp"
                                                      undulate_thread_placement "-Wl,--pop-state"
                                                      undulate::cli undulate_options
                                                      OpenMP::OpenMP_CXX)
  target_include_directories(thread_placement_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME thread_placement_test COMMAND thread_placement_test placed)
  set(placement_variables OMP_PROC_BIND OMP_PLACES GOMP_CPU_AFFINITY OMP_DYNAMIC OMP_NESTED
                          OMP_MAX_ACTIVE_LEVELS OMP_NUM_THREADS)
  list(TRANSFORM placement_variables APPEND "=unset:")
  set_tests_properties(thread_placement_test PROPERTIES
                       ENVIRONMENT_MODIFICATION "${placement_variables}")
  foreach(setting OMP_PROC_BIND=false OMP_NUM_THREADS=1 OMP_DYNAMIC=true)
    string(REGEX REPLACE "=.*" "" name ${setting})
    add_test(NAME thread_placement_test_${name} COMMAND thread_placement_test unplaced)
    set_tests_properties(thread_placement_test_${name} PROPERTIES ENVIRONMENT ${setting})
  endforeach()
endif()
# undulate's serpenoid-viscous A and dA against an independent numpy implementation
# (scripts/numpy_connection.py, Debian's numpy), on an 11 x 11 field; skipped without numpy.
add_test(NAME numpy_connection_test
         COMMAND bash -c "/usr/bin/python3 -c 'import numpy' 2>/dev/null || exit 77; \
                          \"$1\" -q field serpenoid-viscous --grid 11 --out \"$2\" && \
                          /usr/bin/python3 \"$3\" 11 \"$2/field.csv\"" numpy_connection_test
                 $<TARGET_FILE:undulate> ${CMAKE_CURRENT_BINARY_DIR}/numpy_connection_work
                 ${PROJECT_SOURCE_DIR}/scripts/numpy_connection.py)
set_tests_properties(numpy_connection_test PROPERTIES SKIP_RETURN_CODE 77)
# sweep and batch under `mpirun --oversubscribe -np 2|3` against serial runs (docs/parallel.md).
# Not under the sanitizers: OpenMPI's own allocations that it never frees make LeakSanitizer fail
# every rank at exit, from unloaded components that no suppression can name (docs/parallel.md).
if(NOT UNDULATE_SANITIZE)
  add_executable(parallel_job_test parallel/job_test.cpp)
  target_link_libraries(parallel_job_test PRIVATE undulate::parallel undulate::core undulate_options)
  target_include_directories(parallel_job_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME mpi_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh
                                 $<TARGET_FILE:undulate> ${CMAKE_CURRENT_BINARY_DIR}/mpi_work
                                 ${UNDULATE_DATA_DIR} $<TARGET_FILE:parallel_job_test>)
  set_tests_properties(mpi_test PROPERTIES TIMEOUT 900)
endif()
# The release build runs the quick paper, interrupts and resumes it; under the sanitizers (where a
# quick paper takes about 10 minutes of CI) only the argument checks run.
if(UNDULATE_SANITIZE)
  set(paper_test_mode arguments)
else()
  set(paper_test_mode full)
endif()
add_test(NAME paper_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paper_test.sh
                                 $<TARGET_FILE:undulate> ${CMAKE_CURRENT_BINARY_DIR}/paper_work
                                 ${paper_test_mode})
set_tests_properties(paper_test PROPERTIES TIMEOUT 1200)

# pytest tests of the Python package (only where it is built: not under the sanitizers).
if(TARGET undulate_python)
  add_test(NAME python_test
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_test PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${UNDULATE_PYTHON_DIR};UNDULATE_EXE=$<TARGET_FILE:undulate>;UNDULATE_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/python_work;MPLBACKEND=Agg")
endif()

# `cmake --install` and find_package(undulate) from a consumer project (not under the sanitizers:
# the consumer is built without them).
if(NOT UNDULATE_SANITIZE)
  add_test(NAME install_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                                     ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_work)
  set_tests_properties(install_test PROPERTIES TIMEOUT 600)
endif()
target_sources(mechanics_io_test PRIVATE mechanics_io/presets_test.cpp)
