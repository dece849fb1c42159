# surface: free surface, reference volume, sensor models, surface files (docs/surface.md).
# CGAL stays private: no public header includes it, so dependants do not pay for it.
silosense_module(surface
  SOURCES src/particle_bed.cpp src/height_grid.cpp src/tin_volume.cpp src/sensors.cpp
          src/scanner.cpp src/frame_volume.cpp src/surface_file.cpp src/mesh_export.cpp
          src/heap_angle.cpp src/surface_xdmf.cpp
  DEPS silosense::io Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL fmt::fmt ${HDF5_C_LIBRARIES})
target_include_directories(silosense_surface SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})

if(SILOSENSE_BUILD_BENCH AND TARGET benchmark::benchmark)
  add_executable(surface_bench bench/surface_bench.cpp)
  target_link_libraries(surface_bench PRIVATE silosense::surface benchmark::benchmark)
  silosense_warnings(surface_bench)
endif()
