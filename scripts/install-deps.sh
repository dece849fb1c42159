#!/usr/bin/env bash
# Installs the Debian 12 packages silosense needs to build, test and run.
# Idempotent: does nothing when every package is present; uses sudo only when not root.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config clang-format ccache
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libnlopt-cxx-dev libnlopt-dev
  libhdf5-dev hdf5-tools
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev
  python3-h5py python3-numpy
  gnuplot-nox
  # LIGGGHTS-PUBLIC 3.8 and Open MPI: the large-silo route (docs/scale-out.md, "LIGGGHTS") and
  # its round-trip test. liggghts takes about 117 MB installed (libvtk9.1 and TBB are most of
  # it), Open MPI about 30 MB more (libopenmpi3, UCX, PMIx, hwloc) on a bare Debian 12.
  liggghts openmpi-bin
)
# chromium runs the report's browser test (tests/report); SILOSENSE_BROWSER_DEPS=0 leaves it out.
if [[ "${SILOSENSE_BROWSER_DEPS:-1}" == 1 ]]; then PACKAGES+=(chromium); fi
# snakemake runs the ensemble workflow and its test (tests/ensemble/test_workflow.cpp, skipped
# without it); about 70 packages and 680 MB on a bare Debian 12 (mostly Python libraries it
# depends on). SILOSENSE_WORKFLOW_DEPS=0 leaves it out.
if [[ "${SILOSENSE_WORKFLOW_DEPS:-1}" == 1 ]]; then PACKAGES+=(snakemake); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then exit 0; fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
