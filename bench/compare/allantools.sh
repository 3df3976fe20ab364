#!/usr/bin/env bash
# latent allan against allantools (issue 16), same arrays, one run. allantools is not vendored:
# point ALLANTOOLS_DIR at its source tree (e.g. a snapshot of github.com/aewallin/allantools);
# Debian's numpy is used (/usr/bin/python3). Skips when ALLANTOOLS_DIR is unset.
#   ALLANTOOLS_DIR=/path/to/allantools bash bench/compare/allantools.sh [build/release/latent] [--quick]
set -euo pipefail
cd "$(dirname "$0")/../.."
exec /usr/bin/python3 bench/compare/allantools_bench.py "${1:-build/release/latent}" "${@:2}"
