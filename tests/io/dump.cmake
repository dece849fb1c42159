# LAMMPS/LIGGGHTS dump import and snapshot-rejection tests; included by tests/io/CMakeLists.txt.
include_guard(GLOBAL)
silosense_test(io_lammps_dump_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_lammps_dump.cpp
               LIBS silosense::io ZLIB::ZLIB LABEL unit)
# Damages files through the HDF5 C API itself, to write what our writer never would.
silosense_test(io_snapshot_rejects_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_rejects.cpp
               LIBS silosense::io ${HDF5_C_LIBRARIES} LABEL unit)
if(TARGET io_snapshot_rejects_test)  # absent when SILOSENSE_TEST_LABELS leaves it out
  target_include_directories(io_snapshot_rejects_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
endif()
