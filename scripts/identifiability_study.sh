#!/usr/bin/env bash
# Full-scale Monte Carlo study of issue 17 (docs/validation.md, "Identifiability (issue 17)"):
# runs the identifiability MC test with R replicates per (model, N) and writes its markdown tables.
#   scripts/identifiability_study.sh [R] [table.md]      (defaults: 200, /tmp/ident.md)
# Needs a Release build of test_gmwm_mc: cmake --preset release &&
#   cmake --build --preset release --target test_gmwm_mc
set -euo pipefail
cd "$(dirname "$0")/.."
R="${1:-200}"
TABLE="${2:-/tmp/ident.md}"
LATENT_IDENT_MC_R="$R" LATENT_IDENT_MC_TABLE="$TABLE" \
  build/release/tests/test_gmwm_mc \
  --gtest_filter='GmwmIdentifiabilityMonteCarlo.CoverageOfOkFitsAndNoSilentFailures'
