cordem_test_binary(cordem_scene_tests
  SOURCES scene_test.cpp
  DEPS cordem_core nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cordem_scene_tests cordem)

# The camera's w_Y on known rotations and a grain in free flight: no collision, fast.
cordem_test_binary(cordem_camera_tests
  SOURCES camera_test.cpp
  DEPS cordem_scene
  LABELS unit physics)

# The rig solves run several slides each: the slowest tests of the suite.
cordem_test_binary(cordem_collision_tests
  SOURCES collision_run_test.cpp
  DEPS cordem_scene cordem_calibrate
  LABELS slow physics)
add_dependencies(cordem_collision_tests cordem)

# VTK frames and the ParaView state against mechanics (momentum, rigid-body kinematics, closed surfaces).
cordem_test_binary(cordem_frames_tests
  SOURCES frames_test.cpp
  DEPS cordem_scene
  LABELS unit physics)
