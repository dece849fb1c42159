# DEM throughput: particle-steps per second of a settled bed on 1 and 2 threads.
add_executable(dem_throughput dem_throughput.cpp)
target_link_libraries(dem_throughput PRIVATE silosense::dem)
silosense_warnings(dem_throughput)
# The silosense half of bench/vs_liggghts: settle a silo preset, export it to LIGGGHTS, time the discharge.
add_executable(silo_discharge_bench silo_discharge_bench.cpp)
target_link_libraries(silo_discharge_bench PRIVATE silosense::scenario silosense::io fmt::fmt)
silosense_warnings(silo_discharge_bench)
