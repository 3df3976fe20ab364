#!/usr/bin/env bash
# Full-scale Monte Carlo study of issue 14 (docs/validation.md, "GNSS regression (GMWMX)"): runs
# the GMWMX trend-coverage MC test with R replicates per noise truth (WN+PL and WN+FL, each with 0 %
# and 20 % missing days; GMWMX, GMWMX-2 and OLS on every series, the MLE on the first R_MLE) and
# prints its markdown tables.
#   scripts/gmwmx_study.sh [R] [table-prefix] [R_MLE]  (defaults: 500, /tmp/gmwmx_mc, R)
# At R = R_MLE = 500 on the 2 cores (with other jobs beside it): 31 min for WN+FL and 56 min for
# WN+PL, nearly all of it the MLE (PL's κ is one more parameter: its fits take twice as long).
# Writes <prefix>.WN+PL.md and <prefix>.WN+FL.md. Needs a Release build of test_regression_mc
# (BUILD_DIR, default build/release): cmake --preset release &&
#   cmake --build --preset release --target test_regression_mc
# GTEST_FILTER selects one truth, e.g. GTEST_FILTER='*PowerLaw*'.
set -euo pipefail
cd "$(dirname "$0")/.."
R="${1:-500}"
PREFIX="${2:-/tmp/gmwmx_mc}"
R_MLE="${3:-$R}"
BUILD_DIR="${BUILD_DIR:-build/release}"
start=$(date +%s)
status=0
LATENT_GMWMX_MC_R="$R" LATENT_GMWMX_MC_MLE_R="$R_MLE" LATENT_GMWMX_MC_TABLE="$PREFIX" \
  "$BUILD_DIR"/tests/test_regression_mc --gtest_filter="${GTEST_FILTER:-GmwmxMonteCarlo.*}" \
  >"$PREFIX.log" 2>&1 || status=$?
for f in "$PREFIX".WN+PL.md "$PREFIX".WN+FL.md; do [ -f "$f" ] && cat "$f"; done
grep -E '^\[  (PASSED|FAILED) |Failure|Expected|Which is|actual' "$PREFIX.log" || true
echo "R = $R (MLE $R_MLE), $(nproc) cores, $(( $(date +%s) - start )) s wall, test exit status $status (log: $PREFIX.log)"
exit "$status"
