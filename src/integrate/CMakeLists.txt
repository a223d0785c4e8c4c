cordem_module(integrate
  SOURCES rotation.cpp sphere_steps.cpp world.cpp invariants.cpp
  DEPS cordem_contact cordem_io $<$<BOOL:${CORDEM_OPENMP}>:OpenMP::OpenMP_CXX>)
if(CORDEM_VALIDATE)
  # PUBLIC: tests and callers see the same setting as the World::step that checks invariants.
  target_compile_definitions(cordem_integrate PUBLIC CORDEM_VALIDATE)
endif()
# world.cpp instantiates the contact loop once per law (contact/laws.hpp): with GCC's default unit-growth budget
# the inliner stops before Eigen's small vector operations in those loops and the step costs 20 % more. Inlining
# does not change results (no FP contraction, cordem_warnings.cmake).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(world.cpp PROPERTIES COMPILE_OPTIONS "--param=inline-unit-growth=400")
endif()
# The spheres' steps are written to be vectorised, like the law's sweep (src/contact/CMakeLists.txt):
# the same flags, which change no result, and the baseline loop only under the sanitizers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CORDEM_SANITIZE)
  set_source_files_properties(sphere_steps.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
endif()
if(CORDEM_SANITIZE)
  set_source_files_properties(sphere_steps.cpp PROPERTIES COMPILE_DEFINITIONS CORDEM_NO_VECTOR_CLONES)
endif()
