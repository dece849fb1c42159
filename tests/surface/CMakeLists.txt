silosense_test(surface_verification_tests
  SOURCES test_tin_volume.cpp test_lattice_volume.cpp
  LIBS silosense::surface
  LABEL verification)
