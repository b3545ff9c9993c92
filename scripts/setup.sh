#!/usr/bin/env bash
# All set-up on a fresh Debian 12 machine: install the Debian packages,
# configure a Release build in build/ and build everything. Safe to re-run:
# apt skips what is installed and the build is incremental.
#   BUILD_DIR=dir  build somewhere else        CMAKE_ARGS="..."  extra cmake options
#   CI=true        also turns warnings into errors
set -euo pipefail
cd "$(dirname "$0")/.."

# libopenmpi-dev and openmpi-bin are optional for the build (`mpirun -n P
# deconflict study run`, docs/CLUSTER.md; -DDECONFLICT_MPI=OFF builds without).
# libjs-three and libjs-dygraphs are embedded into `deconflict view` pages at
# build time; chromium runs the browser tests of those pages. python3-pip,
# python3-venv, python3-setuptools and python3-wheel are what `pip install .`
# of the Python module needs (README, "From Python"), and its test.
packages=(cmake g++ make libeigen3-dev libnlopt-cxx-dev libceres-dev libtbb-dev libbenchmark-dev
          libgtest-dev googletest nlohmann-json3-dev libcli11-dev libpagmo-dev python3 python3-matplotlib
          python3-numpy python3-scipy python3-pandas python3-statsmodels python3-dev pybind11-dev
          python3-pytest python3-optuna python3-pip python3-venv python3-setuptools python3-wheel
          libgeographiclib-dev libopenmpi-dev openmpi-bin libjs-three libjs-dygraphs chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build_dir="${BUILD_DIR:-build}"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DDECONFLICT_WERROR="$werror" ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
