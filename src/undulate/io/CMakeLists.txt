add_library(undulate_io config.cpp atomic_file.cpp results.cpp progress.cpp csv_reader.cpp
                        hdf5_file.cpp tracks.cpp output_set.cpp bytes.cpp task_runner.cpp)
add_library(undulate::io ALIAS undulate_io)
target_link_libraries(undulate_io PUBLIC undulate::core nlohmann_json::nlohmann_json
                                  PRIVATE undulate_options OpenMP::OpenMP_CXX)
# Dragonbox's header-only to_decimal gives the CSV numbers' digits (results.cpp); its headers only,
# not its target, so the installed package needs no Dragonbox.
target_include_directories(
  undulate_io SYSTEM PRIVATE $<TARGET_PROPERTY:dragonbox::dragonbox,INTERFACE_INCLUDE_DIRECTORIES>)
# toml++ is compiled into undulate_io, header-only in config.cpp, rather than linked as Debian's
# libtomlplusplus.so, which needs libstdc++.so: the executable links the C++ runtime in
# (cli/CMakeLists.txt), and no library it loads at its start may need the shared one. Only
# config.cpp includes it (config.hpp keeps the tables opaque): toml++ is not part of the
# library's headers, nor a dependency of the installed package.
target_include_directories(
  undulate_io SYSTEM PRIVATE $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
# toml++ 3.3.0 (Debian bookworm) reaches its TOML_UNREACHABLE (__builtin_unreachable) when it asks
# whether some non-ASCII code points are whitespace (is_non_ascii_horizontal_whitespace's switch
# lacks their cases; upstream issues 190 and 295, fixed after 3.3.0 by answering "no"). The built
# code answers "no" for them (tests/io/config_test.cpp: NonAsciiTextWhereTomlLooksForWhitespace).
# Compiled into undulate_io, the library is under the sanitizers too; config.cpp (toml++'s
# implementation and the configuration reader) without the unreachable check, which would stop
# the fuzz test inside the library.
if(UNDULATE_SANITIZE)
  set_source_files_properties(config.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=unreachable)
endif()

# HDF5 is loaded when a tracker's .h5 file is first read (hdf5_file.cpp), not linked: the build
# compiles against the headers of the HDF5 it found and loads that library by its soname.
list(GET HDF5_C_LIBRARIES 0 undulate_hdf5_library)
foreach(library ${HDF5_C_LIBRARIES})
  if(library MATCHES "libhdf5[^/]*\\.so$")
    set(undulate_hdf5_library ${library})
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${undulate_hdf5_library} OUTPUT_VARIABLE hdf5_headers
                RESULT_VARIABLE hdf5_objdump)
string(REGEX MATCH "SONAME +([^\n ]+)" hdf5_soname "${hdf5_headers}")
if(NOT hdf5_objdump EQUAL 0 OR NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "cannot read the soname of ${undulate_hdf5_library}")
endif()
message(STATUS "HDF5 is loaded on demand as ${CMAKE_MATCH_1}")
target_include_directories(undulate_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(undulate_io PRIVATE UNDULATE_HDF5_LIBRARY="${CMAKE_MATCH_1}"
                                               ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
