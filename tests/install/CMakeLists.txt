# A consumer of an installed silosense (scripts/check-install.sh builds it against
# `cmake --install` output): find_package gives the module targets and their headers.
cmake_minimum_required(VERSION 3.25)
project(silosense_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(silosense 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE silosense::dem silosense::surface)
