cordem_test_binary(cordem_body_tests
  SOURCES material_test.cpp
  DEPS cordem_body
  LABELS unit physics)
