# DEM tests: unit (API, history, walls, guards) and verification (analytic and published results).
silosense_test(dem_unit_tests SOURCES engine_unit_test.cpp LIBS silosense::dem fmt::fmt LABEL unit)
silosense_test(dem_linear_tests SOURCES linear_contact_test.cpp LIBS silosense::dem LABEL verification)
