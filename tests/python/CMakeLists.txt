# The Python module (src/python) against the executable, and an install into a fresh prefix. Each test case is one
# ctest test, run with the build's python/ folder on PYTHONPATH.
set(cordem_python_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  CORDEM_BIN=$<TARGET_FILE:cordem>
  CORDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  CORDEM_BUILD_DIR=${PROJECT_BINARY_DIR}
  CORDEM_PYTHON_INSTALL_DIR=${CORDEM_PYTHON_INSTALL_DIR}
  CORDEM_CMAKE=${CMAKE_COMMAND}
  PYTHONDONTWRITEBYTECODE=1)
foreach(case Collide Grain Analyze Simulate Calibrate)
  add_test(NAME python.${case}
           COMMAND ${Python_EXECUTABLE} -m unittest -v test_module.${case}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${case} PROPERTIES ENVIRONMENT "${cordem_python_env}" LABELS "cli;python")
endforeach()
add_test(NAME python.Install COMMAND ${Python_EXECUTABLE} -m unittest -v test_install
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.Install PROPERTIES ENVIRONMENT "${cordem_python_env}" LABELS "cli;python")
