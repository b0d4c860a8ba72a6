add_library(undulate_io config.cpp atomic_file.cpp results.cpp progress.cpp csv_reader.cpp
                        hdf5_file.cpp tracks.cpp output_set.cpp bytes.cpp task_runner.cpp)
add_library(undulate::io ALIAS undulate_io)
target_link_libraries(undulate_io PUBLIC undulate::core tomlplusplus::tomlplusplus
                                         nlohmann_json::nlohmann_json PRIVATE undulate_options HDF5::HDF5
                                         OpenMP::OpenMP_CXX)
