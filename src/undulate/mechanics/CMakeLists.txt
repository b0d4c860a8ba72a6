add_library(undulate_mechanics body.cpp force_law.cpp segment_integral.cpp vector_isa.cpp rft.cpp
                               contact.cpp solver.cpp model.cpp linear_connection.cpp
                               connection.cpp gait.cpp displacement.cpp field.cpp hodge.cpp
                               optimal_frame.cpp
                               optimize.cpp)
add_library(undulate::mechanics ALIAS undulate_mechanics)
target_link_libraries(undulate_mechanics PUBLIC undulate::core
                                         PRIVATE undulate_options OpenMP::OpenMP_CXX NLopt::nlopt)
# Vector square roots in the segment integrals' SIMD lanes need sqrt free of errno (nothing reads
# it).
set_source_files_properties(segment_integral.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# libmvec (glibc's vector cos and sin) for LinearConnection's headings, where glibc ships it.
find_library(UNDULATE_LIBMVEC mvec)
if(UNDULATE_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(undulate_mechanics PRIVATE UNDULATE_HAS_LIBMVEC=1)
  target_link_libraries(undulate_mechanics PRIVATE ${UNDULATE_LIBMVEC})
endif()
