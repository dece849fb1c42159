# calibrate: fits material parameters to a measured discharge rate, levels and heap angle.
silosense_module(calibrate
  SOURCES src/calibration_spec.cpp src/calibrator.cpp src/silo_evaluator.cpp
  DEPS silosense::io silosense::scenario silosense::surface
  PRIVATE_DEPS silosense::optimize NLopt::nlopt fmt::fmt)
