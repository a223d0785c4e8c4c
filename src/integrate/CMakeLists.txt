cordem_module(integrate
  SOURCES rotation.cpp world.cpp invariants.cpp
  DEPS cordem_contact nlohmann_json::nlohmann_json $<$<BOOL:${CORDEM_OPENMP}>:OpenMP::OpenMP_CXX>)
if(CORDEM_VALIDATE)
  # PUBLIC: tests and callers see the same setting as the World::step that checks invariants.
  target_compile_definitions(cordem_integrate PUBLIC CORDEM_VALIDATE)
endif()
