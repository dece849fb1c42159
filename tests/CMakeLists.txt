include(${PROJECT_SOURCE_DIR}/cmake/Testing.cmake)
# Each module's tests live in their own folder and register with silosense_test().
foreach(dir io dem surface optimize apps report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
