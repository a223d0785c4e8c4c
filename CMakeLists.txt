cmake_minimum_required(VERSION 3.25)
project(cordem VERSION 0.1.0 LANGUAGES CXX)

option(CORDEM_WERROR "Treat warnings as errors" OFF)
option(CORDEM_OPENMP "Parallelise with OpenMP" ON)
# Invariant checks cost a pass over bodies and contacts per step: on by default only where speed does not matter.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(cordem_validate_default ON)
else()
  set(cordem_validate_default OFF)
endif()
option(CORDEM_VALIDATE "Heavy runtime invariant checks" ${cordem_validate_default})
option(CORDEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CORDEM_MPI "Build the MPI task farm of cordem calibrate and sweep (used when MPI is found)" ON)
if(PROJECT_IS_TOP_LEVEL)
  option(CORDEM_BUILD_TESTS "Build the tests" ON)
  option(CORDEM_BUILD_BENCH "Build the benchmarks" ON)
  option(CORDEM_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")

if(CORDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/cordem_warnings.cmake)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
if(CORDEM_OPENMP)
  find_package(OpenMP REQUIRED)
endif()
# Optional: without MPI every command still works in one process (docs/cluster.md).
set(CORDEM_HAVE_MPI OFF)
if(CORDEM_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; the deprecated C++ bindings are not needed
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(CORDEM_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found: building without the MPI task farm")
  endif()
endif()

# The Python module (docs/python.md): on by default where pybind11 is found. Debian's pybind11-dev and python3-numpy
# serve Debian's python3, so that interpreter comes first, over one earlier on PATH (-DPython_EXECUTABLE picks another).
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED Python_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python_ROOT_DIR /usr)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
# An AddressSanitizer-instrumented module cannot load into an uninstrumented python3: off in sanitizer builds.
set(cordem_python_default OFF)
if(pybind11_FOUND AND NOT CORDEM_SANITIZE)
  set(cordem_python_default ON)
endif()
option(CORDEM_PYTHON "Build the Python module (needs pybind11 and the Python headers)" ${cordem_python_default})
if(CORDEM_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "CORDEM_PYTHON needs pybind11 and the Python headers (Debian: pybind11-dev python3-dev)")
  endif()
endif()

# Git commit for provenance records; empty outside a checkout.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE CORDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

add_subdirectory(src)

# `cmake --install build [--prefix DIR]`: bin/cordem, the Python module (src/python), and under share/ the data the
# binary has compiled in (a user's starting point for their own inputs), the examples and the documents.
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cordem/data)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cordem/examples)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(CORDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(CORDEM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(CORDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
