# The Python module `cordem` (docs/python.md): build/python/cordem.*.so, imported with PYTHONPATH=build/python, and
# installed under the prefix's site-packages (the layout of ~/.local and of virtual environments).
pybind11_add_module(cordem_python MODULE NO_EXTRAS cordem_module.cpp)
target_link_libraries(cordem_python PRIVATE cordem_commands)
cordem_set_warnings(cordem_python)
set_target_properties(cordem_python PROPERTIES OUTPUT_NAME cordem LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
set(CORDEM_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where the Python module is installed, relative to the install prefix")
install(TARGETS cordem_python LIBRARY DESTINATION ${CORDEM_PYTHON_INSTALL_DIR})
