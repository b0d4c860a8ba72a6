add_library(undulate_stats hypothesis.cpp)
add_library(undulate::stats ALIAS undulate_stats)
target_link_libraries(undulate_stats PUBLIC undulate::core PRIVATE undulate_options Boost::headers)
