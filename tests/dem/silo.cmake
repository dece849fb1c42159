# Silo scenarios (the lead's part of dem/): validation and small runs.
silosense_test(dem_silo_spec_test SOURCES test_silo_spec.cpp LIBS silosense::dem LABEL unit)
silosense_test(dem_silo_run_test SOURCES test_silo_run.cpp LIBS silosense::dem LABEL regression
               TIMEOUT 900)
