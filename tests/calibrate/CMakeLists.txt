cordem_test_binary(cordem_calibrate_tests
  SOURCES
    bootstrap_test.cpp
    campaign_test.cpp
    golden_section_test.cpp
    inputs_test.cpp
    journal_test.cpp
    measured_fit_test.cpp
    quadratic_fit_test.cpp
    root_finder_test.cpp
    sha256_test.cpp
  DEPS cordem_calibrate
  LABELS unit)
