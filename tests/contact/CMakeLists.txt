cordem_test_binary(cordem_contact_tests
  SOURCES wall_contact_test.cpp cell_grid_test.cpp law_test.cpp law_sweep_test.cpp contact_set_test.cpp
  DEPS cordem_contact
  LABELS unit)

# The dashpot-mass rules need whole worlds and the collision test's meter.
cordem_test_binary(cordem_damping_tests
  SOURCES damping_mass_test.cpp
  DEPS cordem_scene cordem_calibrate
  LABELS physics)

# The energy budget of whole worlds, and the analyser's work integrals against it.
cordem_test_binary(cordem_energy_tests
  SOURCES energy_test.cpp
  DEPS cordem_scene
  LABELS physics)
