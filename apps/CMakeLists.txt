include(${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake)
silosense_embed_scenarios(${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp small_center small_side small_side_holdout
  small_ensemble_base ensembles/small_demo)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(silosense ${app_sources} ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
target_include_directories(silosense PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(silosense PRIVATE silosense::io CLI11::CLI11 fmt::fmt)
foreach(m dem scenario ensemble surface optimize report calibrate inventory flow)
  if(TARGET silosense_${m})
    target_link_libraries(silosense PRIVATE silosense::${m})
  endif()
endforeach()
silosense_warnings(silosense)
