# Warning and floating-point flags applied per target (STYLE.md 3.8).
function(cordem_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    $<$<COMPILE_LANGUAGE:CXX>:-Wold-style-cast>
    -ffp-contract=off)
  if(CORDEM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# One library target per module; dependencies name the modules below it in the DAG.
function(cordem_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(cordem_${name} STATIC ${M_SOURCES})
  target_include_directories(cordem_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(cordem_${name} PUBLIC ${M_DEPS})
  target_compile_features(cordem_${name} PUBLIC cxx_std_20)
  # The Python module links these static libraries into a shared object.
  if(CORDEM_PYTHON)
    set_target_properties(cordem_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  cordem_set_warnings(cordem_${name})
endfunction()

# One test binary per module (STYLE.md 3.7).
function(cordem_test_binary name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  cordem_set_warnings(${name})
  target_compile_definitions(${name} PRIVATE
    CORDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CORDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # gtest_discover_tests splits its PROPERTIES on ';', so a second label became a property name of its own and
  # was lost (ctest -L physics found nothing). The labels are set instead by a ctest include file that runs
  # after the discovered tests are defined, on the list discovery leaves in ${name}_TESTS.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS)
  if(T_LABELS)
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${labels_file}"
      "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  endif()
endfunction()

# Sources written to be vectorised (core/vector_clones.hpp): -O3 runs GCC's loop vectoriser with its full cost
# model, and neither flag changes a result: sqrt need not set errno, and floating-point exceptions are never
# inspected. FP contraction stays off (cordem_set_warnings), so every lane gives the bits of the scalar code.
# Under the sanitizers one baseline loop is enough to check (the clones give the same bits, which the optimised
# builds' tests check). Call it from the CMakeLists.txt of the sources' target (a directory property).
function(cordem_vectorised_sources)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CORDEM_SANITIZE)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
  endif()
  if(CORDEM_SANITIZE)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_DEFINITIONS CORDEM_NO_VECTOR_CLONES)
  endif()
endfunction()
