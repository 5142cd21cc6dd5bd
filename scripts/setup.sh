#!/usr/bin/env bash
# Installs every Debian package that the build, the tests, the scripts and the plots need.
# Idempotent and non-interactive: safe to run on every invocation of reproduce.sh / test.sh.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang libclang-rt-dev
  libeigen3-dev libceres-dev libnlopt-dev libnlopt-cxx-dev libomp-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  libboost-dev libfmt-dev libtomlplusplus-dev libcli11-dev libmatio-dev libhdf5-dev nlohmann-json3-dev
  python3 python3-numpy python3-scipy python3-matplotlib
  pybind11-dev python3-pybind11 python3-pytest python3-dev
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} system packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
