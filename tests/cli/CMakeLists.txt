# CLI tests run the cordem executable; each owner adds its own binary here.
cordem_test_binary(cordem_cli_lab_tests
  SOURCES lab_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json fmt::fmt
  LABELS cli)
add_dependencies(cordem_cli_lab_tests cordem)
cordem_test_binary(cordem_cli_calibrate_tests
  SOURCES calibrate_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json fmt::fmt
  LABELS cli)
add_dependencies(cordem_cli_calibrate_tests cordem)
cordem_test_binary(cordem_cli_grain_tests
  SOURCES grain_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_cli_grain_tests cordem)
cordem_test_binary(cordem_cli_analyze_tests
  SOURCES analyze_test.cpp
  DEPS cordem_analysis nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_cli_analyze_tests cordem)
cordem_test_binary(cordem_cli_reliability_tests
  SOURCES reliability_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_cli_reliability_tests cordem)
cordem_test_binary(cordem_cli_sweep_tests
  SOURCES sweep_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json fmt::fmt
  LABELS cli)
add_dependencies(cordem_cli_sweep_tests cordem)
cordem_test_binary(cordem_cli_step_travel_tests
  SOURCES step_travel_test.cpp
  DEPS cordem_core
  LABELS cli)
add_dependencies(cordem_cli_step_travel_tests cordem)
if(CORDEM_HAVE_MPI)
  # Runs mpirun with 1 to 3 ranks (docs/cluster.md); only where the farm is built.
  if(MPIEXEC_EXECUTABLE)
    cordem_test_binary(cordem_cli_mpi_tests
      SOURCES mpi_test.cpp
      DEPS cordem_core nlohmann_json::nlohmann_json
      LABELS mpi)
    target_compile_definitions(cordem_cli_mpi_tests PRIVATE CORDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    add_dependencies(cordem_cli_mpi_tests cordem)
  endif()
else()
  cordem_test_binary(cordem_cli_no_mpi_tests
    SOURCES no_mpi_test.cpp
    DEPS cordem_core
    LABELS cli)
  add_dependencies(cordem_cli_no_mpi_tests cordem)
endif()
