cordem_test_binary(cordem_physics_tests
  SOURCES chung_ooi_test.cpp rigid_body_test.cpp analyser_engine_test.cpp fast_forward_test.cpp
    fast_forward_gap_test.cpp exact_free_flight_test.cpp
  DEPS cordem_integrate cordem_analysis cordem_scene
  LABELS physics)
