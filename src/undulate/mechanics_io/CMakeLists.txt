add_library(undulate_mechanics_io model_file.cpp presets.cpp gait_spec.cpp report.cpp sweep.cpp
                                  field_tasks.cpp optimize_report.cpp)
add_library(undulate::mechanics_io ALIAS undulate_mechanics_io)
target_link_libraries(undulate_mechanics_io PUBLIC undulate::mechanics undulate::io
                                            PRIVATE undulate_options OpenMP::OpenMP_CXX)
