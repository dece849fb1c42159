# io: file formats shared by every stage (scenario TOML toolkit, snapshot HDF5, surface files).
silosense_module(io
  SOURCES src/errors.cpp src/version.cpp
  DEPS fmt::fmt
  PRIVATE_DEPS ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus ZLIB::ZLIB)
target_include_directories(silosense_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(silosense_io PRIVATE SILOSENSE_VERSION="${PROJECT_VERSION}")
