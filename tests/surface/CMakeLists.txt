silosense_test(surface_verification_tests
  SOURCES test_tin_volume.cpp test_lattice_volume.cpp test_heap_angle.cpp
  LIBS silosense::surface
  LABEL verification)
silosense_test(surface_unit_tests
  SOURCES test_sensors.cpp test_bad_input.cpp test_surface_file.cpp
  LIBS silosense::surface
  LABEL unit)
# The two subcommands, compiled from apps/src without the rest of the CLI.
silosense_test(surface_command_tests
  SOURCES test_commands.cpp ${PROJECT_SOURCE_DIR}/apps/src/cmd_volume.cpp
          ${PROJECT_SOURCE_DIR}/apps/src/cmd_sensors.cpp ${PROJECT_SOURCE_DIR}/apps/src/run_guarded.cpp
          ${PROJECT_SOURCE_DIR}/apps/src/number_options.cpp
  LIBS silosense::surface silosense::io CLI11::CLI11 fmt::fmt
  LABEL regression)
if(TARGET surface_command_tests)  # absent when SILOSENSE_TEST_LABELS leaves it out
  target_include_directories(surface_command_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/src)
endif()
