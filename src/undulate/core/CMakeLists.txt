configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/undulate/core/version.hpp @ONLY)
add_library(undulate_core error.cpp se2.cpp lie_integrator.cpp runtime_library.cpp)
add_library(undulate::core ALIAS undulate_core)
target_include_directories(undulate_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(undulate_core PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS} PRIVATE undulate_options)
