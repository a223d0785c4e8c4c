cordem_test_binary(cordem_integrate_tests
  SOURCES invariants_test.cpp determinism_test.cpp neighbour_list_test.cpp world_test.cpp
  DEPS cordem_integrate
  LABELS unit physics)
