# DEM throughput: particle-steps per second of a settled bed on 1 and 2 threads.
add_executable(dem_throughput dem_throughput.cpp)
target_link_libraries(dem_throughput PRIVATE silosense::dem)
silosense_warnings(dem_throughput)
