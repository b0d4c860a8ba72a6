configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/undulate/core/version.hpp @ONLY)
add_library(undulate_core error.cpp se2.cpp lie_integrator.cpp)
add_library(undulate::core ALIAS undulate_core)
target_include_directories(undulate_core PUBLIC ${PROJECT_SOURCE_DIR}/src
                                                ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(undulate_core PUBLIC Eigen3::Eigen PRIVATE undulate_options)
