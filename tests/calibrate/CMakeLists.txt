# Calibration: the search and its log on analytic objectives, the lid sensors on an analytic
# bed, and the command end to end on a tiny silo.
silosense_test(calibrate_tests SOURCES test_calibrate.cpp LIBS silosense::calibrate
               LABEL verification TIMEOUT 120)
silosense_test(calibrate_cli_tests SOURCES test_calibrate_cli.cpp LIBS fmt::fmt nlohmann_json::nlohmann_json
               LABEL regression TIMEOUT 300)
if(TARGET calibrate_cli_tests)  # absent when SILOSENSE_TEST_LABELS leaves it out
  add_dependencies(calibrate_cli_tests silosense)
endif()
if(TARGET calibrate_cli_tests)
  target_include_directories(calibrate_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
endif()
