include(${PROJECT_SOURCE_DIR}/cmake/Testing.cmake)
# Each module's tests live in their own folder and register with silosense_test().
foreach(dir io dem scenario ensemble surface optimize calibrate inventory flow report apps
    reliability fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# `cmake --build BUILD --target silosense_tests` builds the test executables (and what they
# depend on) without the benchmarks or anything else.
get_property(silosense_test_targets GLOBAL PROPERTY SILOSENSE_TEST_TARGETS)
add_custom_target(silosense_tests)
if(silosense_test_targets)
  add_dependencies(silosense_tests ${silosense_test_targets})
endif()
