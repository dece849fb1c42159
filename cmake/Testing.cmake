include(GoogleTest)
# silosense_test(NAME SOURCES ... LIBS ... LABEL unit|verification|regression|long [TIMEOUT s]
#                [COST s]): COST, about a case's seconds, makes ctest -j start the long ones first.
# One GoogleTest executable; each TEST() becomes a ctest case carrying the label.
function(silosense_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT;COST" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    message(FATAL_ERROR "silosense_test(${name}): LABEL is required")
  endif()
  if(T_LABEL STREQUAL "long" AND NOT SILOSENSE_LONG_TESTS)
    return()
  endif()
  # SILOSENSE_TEST_LABELS (a list, e.g. "unit"): only those tests are built and registered (the
  # sanitizer build of .ci/run runs the unit tests alone and need not compile the rest).
  if(SILOSENSE_TEST_LABELS AND NOT T_LABEL IN_LIST SILOSENSE_TEST_LABELS)
    return()
  endif()
  set_property(GLOBAL APPEND PROPERTY SILOSENSE_TEST_TARGETS ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_SOURCES})
  # tests/support: helpers shared by the tests of several modules (presets, tolerances).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SILOSENSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SILOSENSE_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SILOSENSE_PYTHON="${SILOSENSE_DEBIAN_PYTHON}")
  silosense_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  # Scratch files go under the build tree, so two trees testing at once never share a path.
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/tmp)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} COST ${T_COST}
                       ENVIRONMENT "TMPDIR=${PROJECT_BINARY_DIR}/tmp"
                       DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()
