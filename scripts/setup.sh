#!/usr/bin/env bash
# Installs the Debian packages millsense needs (only the missing ones) and
# configures + builds the project in build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(build-essential cmake libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libgtest-dev
      python3 python3-matplotlib python3-numpy python3-pil
      libopenmpi-dev openmpi-bin)  # MPI is optional for the build; the sweep tests run mpirun
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
