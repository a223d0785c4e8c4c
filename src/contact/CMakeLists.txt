cordem_module(contact
  SOURCES options.cpp hertz_mindlin.cpp laws.cpp law_sweep.cpp contact_set.cpp neighbour_lists.cpp cell_grid.cpp
          wall_contact.cpp
  DEPS cordem_body)
# The law's sweep is written to be vectorised (contact/law_sweep.hpp): -O3 runs GCC's loop vectoriser with its
# full cost model, and neither flag below changes a result: sqrt need not set errno (its argument is never
# negative in a contact that exists), and floating-point exceptions are never inspected. FP contraction stays off
# (cordem_warnings.cmake), so every lane gives the bits of the scalar evaluation.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CORDEM_SANITIZE)
  set_source_files_properties(law_sweep.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
endif()
# Under the sanitizers one baseline loop per law is enough to check (the clones give the same bits, which the
# optimised builds' tests check): three instrumented -O3 copies of every loop take minutes to compile.
if(CORDEM_SANITIZE)
  set_source_files_properties(law_sweep.cpp PROPERTIES COMPILE_DEFINITIONS CORDEM_NO_VECTOR_CLONES)
endif()
