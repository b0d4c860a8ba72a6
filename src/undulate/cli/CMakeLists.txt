add_library(undulate_cli command.cpp analyze_command.cpp batch_command.cpp field_command.cpp gait_command.cpp presets_command.cpp sweep_command.cpp
                         optimize_command.cpp paper_command.cpp
                         demo_command.cpp figures.cpp
                         mechanics_output.cpp)
add_library(undulate::cli ALIAS undulate_cli)
target_link_libraries(undulate_cli PUBLIC undulate::mechanics_io undulate::kinematics undulate::stats undulate::io
                                          CLI11::CLI11
                                   PRIVATE undulate_options OpenMP::OpenMP_CXX)

add_executable(undulate main.cpp)
target_link_libraries(undulate PRIVATE undulate::cli undulate::parallel undulate_options)
set_target_properties(undulate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
