# The README and the docs cite only files the repository has (issue: docs citing documents kept elsewhere).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.citations_resolve
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.citations_resolve PROPERTIES LABELS unit)
endif()
