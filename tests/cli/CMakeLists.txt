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
# Preloaded by the kill tests to SIGKILL cordem at a chosen write. Not sanitized: a preloaded library must not
# bring a sanitizer runtime of its own ahead of the program's.
add_library(cordem_test_kill_at_rename MODULE ${PROJECT_SOURCE_DIR}/tests/support/kill_at_rename.cpp)
target_link_libraries(cordem_test_kill_at_rename PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(cordem_test_kill_at_rename PRIVATE -fno-sanitize=all)
target_link_options(cordem_test_kill_at_rename PRIVATE -fno-sanitize=all)
cordem_set_warnings(cordem_test_kill_at_rename)
add_dependencies(cordem_cli_reliability_tests cordem_test_kill_at_rename)
target_compile_definitions(cordem_cli_reliability_tests PRIVATE
  CORDEM_KILL_AT_RENAME_LIBRARY="$<TARGET_FILE:cordem_test_kill_at_rename>")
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
cordem_test_binary(cordem_cli_error_tests
  SOURCES errors_test.cpp
  DEPS cordem_core
  LABELS cli)
add_dependencies(cordem_cli_error_tests cordem)
cordem_test_binary(cordem_cli_collide_tests
  SOURCES collide_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_cli_collide_tests cordem)
# `cordem track --frames` on sequences the test renders (OpenCV, like the vision module).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
cordem_test_binary(cordem_cli_track_images_tests
  SOURCES track_images_test.cpp
  DEPS cordem_core cordem_geometry nlohmann_json::nlohmann_json fmt::fmt opencv_core opencv_imgproc opencv_imgcodecs
  LABELS cli)
target_include_directories(cordem_cli_track_images_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(cordem_cli_track_images_tests cordem)
cordem_test_binary(cordem_cli_view_tests
  SOURCES view_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_cli_view_tests cordem)
# Runs LIGGGHTS where it is installed (scripts/install-deps.sh installs it); skipped otherwise.
cordem_test_binary(cordem_cli_export_tests
  SOURCES export_test.cpp materials_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json fmt::fmt
  LABELS cli)
add_dependencies(cordem_cli_export_tests cordem)
