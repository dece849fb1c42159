# optimize: volume estimators, layouts and heuristics, objectives, NLopt search (docs/optimize.md).
silosense_module(optimize
  SOURCES
    src/disk_geometry.cpp
    src/estimator.cpp
    src/field_transform.cpp
    src/heuristics.cpp
    src/layout.cpp
    src/objective.cpp
    src/pod_basis.cpp
    src/reading.cpp
    src/search.cpp
  DEPS silosense::io Eigen3::Eigen
  PRIVATE_DEPS NLopt::nlopt fmt::fmt)
