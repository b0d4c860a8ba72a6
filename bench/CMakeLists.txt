add_executable(undulate_bench mechanics_bench.cpp kinematics_bench.cpp)
target_link_libraries(undulate_bench PRIVATE undulate::cli undulate::mechanics_io undulate::kinematics
                                             benchmark::benchmark undulate_options)
