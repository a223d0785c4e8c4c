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
# The spheres' orientation step (integrate/sphere_steps.hpp) is vectorised code.
cordem_vectorised_sources(sphere_steps.cpp)
