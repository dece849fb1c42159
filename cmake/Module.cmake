include(GNUInstallDirs)

# silosense_module(NAME SOURCES ... DEPS ... PRIVATE_DEPS ...): the library silosense::NAME with
# public headers in NAME/include and private sources in NAME/src, installed with its headers
# into the export set that cmake/silosenseConfig.cmake.in makes find_package(silosense) give.
function(silosense_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(silosense_${name} ${M_SOURCES})
  add_library(silosense::${name} ALIAS silosense_${name})
  set_target_properties(silosense_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(silosense_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(silosense_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  silosense_warnings(silosense_${name})
  install(TARGETS silosense_${name} EXPORT silosenseTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
