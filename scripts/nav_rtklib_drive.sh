#!/usr/bin/env bash
# Issue 13's real-data run (docs/navigation.md, "A real drive"): the rtklibexplorer car drive of
# ../shared/data/imu/rtklibexplorer, INS/GNSS with the fixed RTK solutions thinned to 1 Hz, GNSS
# outages of 10 and 30 s, the coasting antenna position against the withheld 4 Hz fixes, error
# against the filter's σ; four variants of the filter model and of the import.
#   scripts/nav_rtklib_drive.sh [table.md]        (default /tmp/nav_rtklib_drive.md)
# Needs the Release build of test_nav_reference: cmake --preset release &&
#   cmake --build --preset release --target test_nav_reference
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-/tmp/nav_rtklib_drive.md}"
LATENT_NAV_DRIVE_TABLE="$OUT" build/release/tests/test_nav_reference \
  --gtest_filter='RecordedDriveReference.*'
echo "table in $OUT"
