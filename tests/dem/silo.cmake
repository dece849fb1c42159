# Silo scenarios (the lead's part of dem/): validation and small runs.
silosense_test(dem_silo_spec_test SOURCES test_silo_spec.cpp LIBS silosense::dem LABEL unit)
silosense_test(dem_silo_run_test SOURCES test_silo_run.cpp LIBS silosense::dem LABEL regression
               TIMEOUT 900)
# Validation against published figures (docs/validation.md): angle of repose of a corn heap.
# 24 s on one idle core since the damped time step lets the heap settle (it was 2-3 CPU-minutes).
silosense_test(dem_repose_test SOURCES test_repose.cpp LIBS silosense::dem silosense::surface
               LABEL verification TIMEOUT 900)
