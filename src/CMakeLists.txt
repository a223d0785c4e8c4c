# Module order is the dependency DAG (STYLE.md 3.1): each module sees only those above it.
# analysis sees only core and io, so it can read any DEM code's exports without the engine.
# vision (image sequences to tracks) sees only core and io too, and is the one module that links OpenCV.
# view (the HTML player) sees only core and io too: it reads a run folder.
foreach(module core geometry body io contact integrate analysis vision view scene calibrate cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# The Python module wraps the commands (cli).
if(CORDEM_PYTHON)
  add_subdirectory(python)
endif()
