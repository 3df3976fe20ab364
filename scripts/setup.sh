#!/usr/bin/env bash
# Installs everything latent needs on Debian 12: Debian's packages, then the report's pinned
# Vega builds from npm (web/package-lock.json, `npm ci`).
# Idempotent and quick when everything is already there (no apt-get update, no npm run then).
set -euo pipefail

packages=(
  build-essential cmake ninja-build g++ git pkg-config
  libeigen3-dev libceres-dev libcli11-dev libfmt-dev nlohmann-json3-dev libyaml-cpp-dev
  libfast-float-dev libboost-dev zlib1g-dev libgeographiclib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang clang-14 libclang-rt-14-dev libfuzzer-14-dev clang-format
  python3 python3-numpy python3-matplotlib bc time
  pybind11-dev python3-pybind11 python3-dev python3-pytest python3-pandas
  python3-dask python3-distributed
  liblz4-dev libbz2-dev libsqlite3-dev
  python3-rosbag python3-roslz4 python3-sensor-msgs python3-geometry-msgs python3-std-msgs
  chromium
)
# npm for the report's Vega builds: Debian's nodejs + npm, unless a Node.js with npm is already
# installed (e.g. NodeSource's nodejs, which bundles npm and conflicts with Debian's npm package).
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The report embeds vega, vega-lite and vega-embed at the versions of web/package-lock.json
# (docs/report.md). npm ci again only when the lock file is newer than the installed tree.
web="$(cd "$(dirname "$0")/.." && pwd)/web"
if [ ! -f "$web/node_modules/.package-lock.json" ] ||
   [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci --prefix web (vega, vega-lite, vega-embed)"
  npm ci --prefix "$web" --no-audit --no-fund --loglevel=error
else
  echo "setup: web/node_modules up to date with web/package-lock.json"
fi
