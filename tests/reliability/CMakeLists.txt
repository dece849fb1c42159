# The reliability matrix (tests/reliability/matrix.h): bad input and faults through the built
# silosense binary; each case a ctest test named Reliability/AREA.Case/NAME.
silosense_test(reliability_matrix_test
               SOURCES matrix.cpp cases_outputs.cpp cases_runaway.cpp
               LIBS fmt::fmt LABEL unit)
if(TARGET reliability_matrix_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  add_dependencies(reliability_matrix_test silosense)
endif()
