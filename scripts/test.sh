#!/usr/bin/env bash
# The project's test command (README "Run the tests"; .ci/run calls exactly this).
#  1. formatting check (clang-format, fails on any diff)
#  2. one clang build with ASan + UBSan (aborting on any report) and libFuzzer coverage: the libFuzzer
#     targets, each run for a bounded time, then the test suite from the same objects without the
#     `slow` (Monte Carlo) and `reference` (real data, whole calibrations of 10⁶-sample recordings)
#     labels. One library build serves both (it was two, a third of CI's time).
#  3. Release build with -Werror, whole test suite (tests labelled `reference` skip without ../shared/data)
set -euo pipefail
cd "$(dirname "$0")/.."

FUZZ_SECONDS=${LATENT_FUZZ_SECONDS:-45}

echo "== 1/3 clang-format check"
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
if [ ${#sources[@]} -gt 0 ]; then
  clang-format --dry-run -Werror "${sources[@]}"
fi
echo "formatting ok (${#sources[@]} files)"

echo "== 2/3 clang ASan+UBSan build: fuzz targets (${FUZZ_SECONDS} s each), then the tests"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
# Each libFuzzer target is single-threaded: run FUZZ_JOBS of them at a time (one per core), each for
# the full FUZZ_SECONDS; their output is printed in order once all have finished.
FUZZ_JOBS=${LATENT_FUZZ_JOBS:-$(nproc)}
fuzz_logs=$(mktemp -d)
fuzz_one() {  # <target> <log>; exit status in <log>.rc
  local target=$1 log=$2 corpus name rc=0
  corpus=$(mktemp -d)
  name=$(basename "$target")
  if [ -d "fuzz/corpus/${name%_fuzz}" ]; then cp -r "fuzz/corpus/${name%_fuzz}/." "$corpus/"; fi
  # -close_fd_mask=3: the targets' own stdout/stderr (e.g. the CLI's error lines) are muted; libFuzzer
  # and the sanitizers still report on their duplicate of stderr.
  "$target" -max_total_time="$FUZZ_SECONDS" -close_fd_mask=3 -print_final_stats=0 "$corpus" \
    >"$log" 2>&1 || rc=$?
  rm -rf "$corpus"
  echo "$rc" >"$log.rc"
}
fuzz_targets=()
for target in build/fuzz/fuzz/*_fuzz; do
  [ -x "$target" ] || continue
  fuzz_targets+=("$target")
  while [ "$(jobs -rp | wc -l)" -ge "$FUZZ_JOBS" ]; do wait -n || true; done
  fuzz_one "$target" "$fuzz_logs/$(basename "$target")" &
done
wait
fuzz_failed=0
for target in "${fuzz_targets[@]}"; do
  name=$(basename "$target")
  echo "fuzzing $name"
  rc=$(cat "$fuzz_logs/$name.rc" 2>/dev/null || echo 1)
  if [ "$rc" -eq 0 ]; then
    tail -n 2 "$fuzz_logs/$name"
  else
    tail -n 60 "$fuzz_logs/$name"
    echo "$name failed (exit $rc)"
    fuzz_failed=1
  fi
done
rm -rf "$fuzz_logs"
if [ "$fuzz_failed" -ne 0 ]; then exit 1; fi

echo "== 2/3 ASan+UBSan tests (same build)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset fuzz

echo "== 3/3 Release build and tests (last, so that its summary closes the log)"
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release
