# Warnings for our own targets only; third-party headers are included as system headers.
function(silosense_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
endfunction()

# silosense_module(NAME SOURCES ... DEPS ...): a library silosense::NAME with public headers in
# NAME/include and private sources in NAME/src.
function(silosense_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(silosense_${name} ${M_SOURCES})
  add_library(silosense::${name} ALIAS silosense_${name})
  target_include_directories(silosense_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(silosense_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  silosense_warnings(silosense_${name})
endfunction()
