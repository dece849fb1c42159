# scenario: scenario readers and drivers (generic, silo fill/settle/discharge, triaxial cell) and
# their checkpoint state, on top of the engine in dem/ (docs/formats.md has the keys).
silosense_module(scenario
  SOURCES src/scenario.cpp src/silo_scenario.cpp src/silo_spec.cpp src/silo_fill.cpp
          src/fill_radius_expansion.cpp src/fill_pluviation.cpp src/material_library.cpp src/silo_progress.cpp src/silo_run.cpp src/silo_driver_state.cpp src/triaxial_spec.cpp src/triaxial_cell.cpp
          src/triaxial_run.cpp src/run_limits.cpp src/liggghts_export.cpp src/liggghts_mesh.cpp
  DEPS silosense::io silosense::dem
  PRIVATE_DEPS fmt::fmt)
