#!/usr/bin/env bash
# Installs the Debian 12 packages crownsph needs, only those that are missing.
# Cheap when nothing is missing: one dpkg query, no apt-get call.
#   --full: also what scripts/test.sh --full needs (clang, its sanitizer and libFuzzer
#   runtimes and its OpenMP, for scripts/fuzz.sh: the terms it reads keys through use it).
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config git
  libsundials-dev libeigen3-dev libspectra-dev libhdf5-dev libtoml11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-matplotlib python3-h5py
  python3-distributed python3-pytest
  openmpi-bin libopenmpi-dev
)
if [ "${1:-}" = "--full" ]; then
  PACKAGES+=(clang libclang-rt-14-dev libomp-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "crownsph: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "crownsph: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
