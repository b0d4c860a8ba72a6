add_library(undulate_kinematics spectral.cpp curvature.cpp wave.cpp trial.cpp clean.cpp phase.cpp
                                coordination.cpp report.cpp batch.cpp synthetic.cpp analysis.cpp)
add_library(undulate::kinematics ALIAS undulate_kinematics)
target_link_libraries(undulate_kinematics PUBLIC undulate::core undulate::io undulate::stats
                                          PRIVATE undulate_options OpenMP::OpenMP_CXX)
