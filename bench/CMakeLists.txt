add_executable(undulate_bench mechanics_bench.cpp)
target_link_libraries(undulate_bench PRIVATE undulate::mechanics benchmark::benchmark
                                             undulate_options)
