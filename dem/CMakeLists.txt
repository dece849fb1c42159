# dem: the discrete element engine (docs/dem_engine.md).
silosense_module(dem
  SOURCES src/particle_store.cpp src/material.cpp src/wall.cpp src/hertz_mindlin.cpp
          src/neighbor_list.cpp src/thread_pool.cpp src/contact_history.cpp src/engine.cpp
          src/engine_report.cpp src/engine_silo.cpp src/engine_checkpoint.cpp
          src/floor_proximity.cpp src/engine_walls_motion.cpp src/engine_bonds.cpp
  DEPS silosense::io Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE_DEPS fmt::fmt)
