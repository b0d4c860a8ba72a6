add_library(undulate_mechanics body.cpp force_law.cpp segment_integral.cpp vector_isa.cpp rft.cpp
                               contact.cpp solver.cpp model.cpp linear_connection.cpp
                               connection.cpp gait.cpp displacement.cpp field.cpp hodge.cpp
                               optimal_frame.cpp
                               optimize.cpp)
add_library(undulate::mechanics ALIAS undulate_mechanics)
target_link_libraries(undulate_mechanics PUBLIC undulate::core
                                         PRIVATE undulate_options OpenMP::OpenMP_CXX)
# NLopt is loaded when an optimisation first runs (optimize.cpp), not linked: compiled against
# the headers of the NLopt the build found, loaded by its soname.
target_include_directories(undulate_mechanics SYSTEM PRIVATE
                           $<TARGET_PROPERTY:NLopt::nlopt,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(undulate_mechanics PRIVATE
                           $<TARGET_PROPERTY:NLopt::nlopt,INTERFACE_COMPILE_DEFINITIONS>
                           UNDULATE_NLOPT_LIBRARY="$<TARGET_SONAME_FILE_NAME:NLopt::nlopt>")
# Vector square roots in the segment integrals' SIMD lanes need sqrt free of errno (nothing reads
# it).
set_source_files_properties(segment_integral.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
