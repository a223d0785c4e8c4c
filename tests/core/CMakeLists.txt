cordem_test_binary(cordem_core_tests
  SOURCES atomic_file_test.cpp progress_test.cpp random_test.cpp suggest_test.cpp
  DEPS cordem_core
  LABELS unit)
