cordem_module(scene
  SOURCES toml_reader.cpp scene_loader.cpp recorder.cpp collision_test.cpp collision_options.cpp frames.cpp paraview_state.cpp
  DEPS cordem_integrate cordem_io cordem_analysis tomlplusplus::tomlplusplus)
