include(${PROJECT_SOURCE_DIR}/cmake/EmbedScenarios.cmake)
silosense_embed_scenarios(${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp small_center small_side small_side_holdout)

# The report of issue 7: a library, so its tests link it instead of compiling it again.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/*.cpp)
add_library(silosense_report STATIC ${report_sources})
target_include_directories(silosense_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(silosense_report PUBLIC silosense::io silosense::surface silosense::optimize
                      CLI11::CLI11 fmt::fmt)
silosense_warnings(silosense_report)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(silosense ${app_sources} ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
target_link_libraries(silosense PRIVATE silosense_report)
target_include_directories(silosense PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(silosense PRIVATE silosense::io CLI11::CLI11 fmt::fmt)
foreach(m dem surface optimize)
  if(TARGET silosense_${m})
    target_link_libraries(silosense PRIVATE silosense::${m})
  endif()
endforeach()
silosense_warnings(silosense)
# Calibration of material parameters (issue 9): a small library, so tests can drive its parts.
file(GLOB calibrate_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/calibrate/*.cpp)
add_library(silosense_calibrate STATIC ${calibrate_sources})
target_include_directories(silosense_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(silosense_calibrate PUBLIC silosense::dem silosense::io silosense::surface
                      PRIVATE NLopt::nlopt fmt::fmt)
silosense_warnings(silosense_calibrate)
target_link_libraries(silosense PRIVATE silosense_calibrate)
