# io reads and writes files: CSV, STL, VTK, templates, and other DEM codes' exports (the EDEM column map is TOML).
cordem_module(io
  SOURCES csv.cpp
  stl.cpp vtk.cpp template_csv.cpp
  checkpoint.cpp cordem_export.cpp liggghts_dump.cpp edem_csv.cpp parameters.cpp dem_inputs.cpp
  DEPS cordem_core cordem_geometry cordem_body nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
