# io: file formats shared by every stage (scenario TOML toolkit, JSON reader, snapshot HDF5,
# surface files).
silosense_module(io
  SOURCES src/errors.cpp src/version.cpp src/snapshot.cpp src/silo_shape.cpp src/silo_shape_h5.cpp
          src/h5_util.cpp src/snapshot_writer.cpp src/snapshot_reader.cpp src/checkpoint_file.cpp
          src/xdmf_writer.cpp src/wall_mesh.cpp src/markup.cpp src/toml_reader.cpp
          src/json_reader.cpp src/ensemble_file.cpp
          src/lammps_dump.cpp src/atomic_file.cpp src/run_output.cpp
  DEPS fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${HDF5_C_LIBRARIES} ZLIB::ZLIB)
target_include_directories(silosense_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(silosense_io PRIVATE SILOSENSE_VERSION="${PROJECT_VERSION}")
