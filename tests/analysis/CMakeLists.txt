# Analyser tests: closed-form eccentric impact, invariances, matrix m, readers (cordem, LIGGGHTS, EDEM), bad input.
cordem_test_binary(cordem_analysis_tests
  SOURCES
    rod_impact_test.cpp
    invariance_test.cpp
    impulse_velocity_test.cpp
    liggghts_test.cpp
    edem_test.cpp
    export_record_test.cpp
    cor_note_test.cpp
  DEPS cordem_analysis
  LABELS unit physics)
# The lab engineer's tests build a separate binary listed there.
include(${CMAKE_CURRENT_SOURCE_DIR}/lab_tests.cmake OPTIONAL)
