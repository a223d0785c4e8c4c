cordem_test_binary(cordem_io_tests
  SOURCES csv_test.cpp
  stl_test.cpp vtk_test.cpp template_csv_test.cpp parameters_test.cpp checkpoint_test.cpp
  DEPS cordem_io
  LABELS unit)
