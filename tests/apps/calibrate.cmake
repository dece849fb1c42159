# Calibration (issue 9): the search and its log on analytic objectives, the surface measures on
# analytic beds, and the command end to end on a tiny silo.
silosense_test(apps_calibrate_test SOURCES test_calibrate.cpp LIBS silosense_calibrate
               LABEL verification TIMEOUT 120)
silosense_test(apps_calibrate_cli_test SOURCES test_calibrate_cli.cpp LIBS fmt::fmt nlohmann_json::nlohmann_json
               LABEL regression TIMEOUT 300)
if(TARGET apps_calibrate_cli_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  add_dependencies(apps_calibrate_cli_test silosense)
endif()
