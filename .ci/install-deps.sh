#!/usr/bin/env bash
# Installs the Debian 12 packages molsph needs, only those missing (root, or sudo). Safe to rerun.
set -euo pipefail
packages=(
  build-essential cmake git clang libclang-rt-14-dev
  libsundials-dev libeigen3-dev libnanoflann-dev libboost-test-dev libfmt-dev libtomlplusplus-dev
  python3-numpy python3-matplotlib python3-vtk9
  python3-pysph   # the peer code of experiments/08_pysph_comparison
  openmpi-bin libopenmpi-dev   # mpirun -n N molsph run ... (optional at build time: CMake option MOLSPH_MPI)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
