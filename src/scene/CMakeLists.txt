cordem_module(scene
  SOURCES
    toml_reader.cpp scene_loader.cpp recorder.cpp frames.cpp paraview_state.cpp
    collision_materials.cpp rig_geometry.cpp collision_config.cpp collision_world.cpp camera.cpp pair_damping.cpp
    collision_run.cpp rig_solver.cpp collision_export.cpp collision_options.cpp
  DEPS cordem_integrate cordem_io cordem_analysis tomlplusplus::tomlplusplus)
