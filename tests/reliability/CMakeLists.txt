# The reliability matrix (tests/reliability/matrix.h): bad input and faults through the built
# silosense binary; each case a ctest test named Reliability/AREA.Case/NAME.
silosense_test(reliability_matrix_test
               SOURCES matrix.cpp cases_outputs.cpp cases_checkpoint.cpp cases_text.cpp
                       cases_cli.cpp cases_hdf5.cpp cases_runaway.cpp cases_plan.cpp
                       cases_export.cpp cases_flow.cpp
               LIBS fmt::fmt nlohmann_json::nlohmann_json LABEL unit)
if(TARGET reliability_matrix_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  add_dependencies(reliability_matrix_test silosense)
  # cases_checkpoint.cpp edits the tool version a checkpoint names.
  target_compile_definitions(reliability_matrix_test PRIVATE
                             SILOSENSE_VERSION_TEXT="${PROJECT_VERSION}")
endif()
