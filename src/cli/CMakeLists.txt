# Each subcommand is one source file that registers itself (cli/command_registry.hpp). The commands are an object
# library shared by the executable and the Python module (src/python): the commands and the DEM forward model
# register themselves from static initialisers, which a static library's link would drop.
add_library(cordem_commands OBJECT
  command_registry.cpp
  cmd_analyze.cpp
  cmd_grain.cpp
  cmd_calibrate.cpp
  cmd_track.cpp cmd_verify.cpp cmd_report.cpp
  cmd_simulate.cpp
  cmd_collide.cpp
  cmd_sweep.cpp
  cmd_view.cpp
  cmd_export.cpp
  dem_model.cpp
)
target_link_libraries(cordem_commands PUBLIC cordem_core CLI11::CLI11 fmt::fmt)
target_link_libraries(cordem_commands PUBLIC cordem_calibrate)
target_link_libraries(cordem_commands PUBLIC cordem_analysis cordem_vision)
target_link_libraries(cordem_commands PUBLIC cordem_scene)
target_link_libraries(cordem_commands PUBLIC cordem_geometry cordem_io cordem_view)
cordem_set_warnings(cordem_commands)
if(CORDEM_PYTHON)
  set_target_properties(cordem_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the Python module
endif()

add_executable(cordem main.cpp)
target_link_libraries(cordem PRIVATE cordem_commands)
cordem_set_warnings(cordem)
set_target_properties(cordem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS cordem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
