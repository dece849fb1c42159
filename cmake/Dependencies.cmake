# Every dependency is a Debian 12 package; each failure names the package to install
# (scripts/install-deps.sh installs them all).
macro(silosense_require name package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "silosense: ${name} not found. Install the Debian package '${package}' "
                        "(or run scripts/install-deps.sh).")
  endif()
endmacro()

silosense_require(Eigen3 libeigen3-dev NO_MODULE)
silosense_require(CGAL libcgal-dev)
silosense_require(NLopt libnlopt-cxx-dev)
silosense_require(HDF5 libhdf5-dev COMPONENTS C)
silosense_require(OpenMP "libgomp1 (part of g++)")
silosense_require(tomlplusplus libtomlplusplus-dev)
silosense_require(nlohmann_json nlohmann-json3-dev 3)
silosense_require(CLI11 libcli11-dev)
silosense_require(fmt libfmt-dev)
silosense_require(ZLIB zlib1g-dev)
if(SILOSENSE_BUILD_TESTS)
  silosense_require(GTest "libgtest-dev libgmock-dev")
endif()
if(SILOSENSE_BUILD_BENCH)
  silosense_require(benchmark libbenchmark-dev)
endif()
# Debian's h5py/numpy belong to /usr/bin/python3, not to whatever python3 is first on PATH.
find_program(SILOSENSE_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
