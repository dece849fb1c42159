silosense_test(io_snapshot_test SOURCES test_snapshot_roundtrip.cpp LIBS silosense::io LABEL unit)
silosense_test(io_toml_reader_test SOURCES test_toml_reader.cpp LIBS silosense::io LABEL unit)
silosense_test(io_json_reader_test SOURCES test_json_reader.cpp LIBS silosense::io LABEL unit)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dump.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/dump.cmake)
endif()
# Checkpoint files; an older format version is written through the HDF5 C API.
silosense_test(io_checkpoint_file_test SOURCES test_checkpoint_file.cpp
               LIBS silosense::io ${HDF5_C_LIBRARIES} LABEL unit)
if(TARGET io_checkpoint_file_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  target_include_directories(io_checkpoint_file_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
endif()
# The snapshot file's guards (fixed-length strings, version 1 files, value checks, a failed
# write); version 1 files are made through the HDF5 C API.
silosense_test(io_snapshot_guards_test SOURCES test_snapshot_guards.cpp
               LIBS silosense::io ${HDF5_C_LIBRARIES} LABEL unit)
if(TARGET io_snapshot_guards_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  target_include_directories(io_snapshot_guards_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
endif()
# The silo's wall meshes for the XDMF sidecars (flat floor, hopper, roof).
silosense_test(io_wall_mesh_test SOURCES test_wall_mesh.cpp LIBS silosense::io LABEL unit)
