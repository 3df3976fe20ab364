#!/usr/bin/env bash
# Full-scale Monte Carlo studies of issue 11 (docs/validation.md, "Model selection and replicates"):
# the selection outcomes (R series per truth and N), the asymptotic-vs-bootstrap optimism, and the
# pooled estimator's coverage and near-stationarity test (R sets of 6 replicates), and the test's
# power against smaller differences in one replicate (R_power sets per difference).
#   scripts/selection_study.sh [R_select] [R_pooled] [dir] [R_power]
#   (defaults: 100, 200, /tmp/selection, 100)
# Needs a Release build of test_gmwm_mc: cmake --preset release &&
#   cmake --build --preset release --target test_gmwm_mc
set -euo pipefail
cd "$(dirname "$0")/.."
R_SELECT="${1:-100}"
R_POOLED="${2:-200}"
DIR="${3:-/tmp/selection}"
R_POWER="${4:-100}"
mkdir -p "$DIR"
bin=build/release/tests/test_gmwm_mc
LATENT_SELECT_MC_R="$R_SELECT" LATENT_SELECT_MC_TABLE="$DIR/select.md" \
  "$bin" --gtest_filter='GmwmSelectMc.UnderfitIsRareAtLargeN' || true
LATENT_SELECT_MC_R="$((R_SELECT / 5))" LATENT_SELECT_MC_OPT_TABLE="$DIR/optimism.md" \
  "$bin" --gtest_filter='GmwmSelectMc.AsymptoticAndBootstrapOptimismAgree' || true
LATENT_POOLED_MC_R="$R_POOLED" LATENT_POOLED_MC_TABLE="$DIR/pooled.md" \
  "$bin" --gtest_filter='GmwmPooledMc.IntervalsCoverAndTheStationarityTestHoldsItsLevel' || true
LATENT_POOLED_MC_R="$R_POWER" LATENT_POOLED_MC_POWER_TABLE="$DIR/power.md" \
  "$bin" --gtest_filter='GmwmPooledMc.PowerAgainstSmallDifferences' || true
echo "tables in $DIR: select.md optimism.md pooled.md power.md"
