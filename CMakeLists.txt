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
if(PROJECT_IS_TOP_LEVEL)
  option(CORDEM_BUILD_TESTS "Build the tests" ON)
  option(CORDEM_BUILD_BENCH "Build the benchmarks" ON)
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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
if(CORDEM_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# Git commit for provenance records; empty outside a checkout.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE CORDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

add_subdirectory(src)

if(CORDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(CORDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
