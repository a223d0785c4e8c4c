# Each subcommand is one source file that registers itself (cli/command_registry.hpp).
add_executable(cordem
  main.cpp
  cmd_analyze.cpp
  cmd_grain.cpp
  cmd_calibrate.cpp
  cmd_track.cpp cmd_verify.cpp cmd_report.cpp
  cmd_simulate.cpp
  cmd_collide.cpp
  cmd_sweep.cpp
  cmd_export.cpp
  dem_model.cpp
)
target_link_libraries(cordem PRIVATE cordem_core CLI11::CLI11 fmt::fmt)
target_link_libraries(cordem PRIVATE cordem_calibrate)
target_link_libraries(cordem PRIVATE cordem_analysis)
target_link_libraries(cordem PRIVATE cordem_scene)
target_link_libraries(cordem PRIVATE cordem_geometry cordem_io)
cordem_set_warnings(cordem)
set_target_properties(cordem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
