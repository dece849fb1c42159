# Surface speed: bed index + height field of a 50,000-particle frame (0.1 s target).
add_executable(height_field_bench height_field_bench.cpp)
target_link_libraries(height_field_bench PRIVATE silosense::surface)
target_include_directories(height_field_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/surface)
silosense_warnings(height_field_bench)
