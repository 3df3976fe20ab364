#!/usr/bin/env bash
# Installs everything latent needs on Debian 12, from Debian's packages only.
# Idempotent and quick when everything is already there (no apt-get update then).
set -euo pipefail

packages=(
  build-essential cmake ninja-build g++ git pkg-config
  libeigen3-dev libceres-dev libcli11-dev libfmt-dev nlohmann-json3-dev libyaml-cpp-dev
  libfast-float-dev libboost-dev zlib1g-dev libgeographiclib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang clang-14 libclang-rt-14-dev libfuzzer-14-dev clang-format
  python3 python3-numpy python3-matplotlib bc time
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
