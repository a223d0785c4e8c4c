#!/usr/bin/env bash
# Reliability checks (docs/reliability.md): the unit suite under AddressSanitizer + UBSan, and the libFuzzer
# targets of every reader. Any failure, sanitizer report or fuzzing finding makes the script fail.
#
#   scripts/reliability.sh asan [CTEST_ARGS...]      build preset asan (build-asan), run ctest -LE slow under it
#   scripts/reliability.sh fuzz [--long SECONDS | --runs N] [TARGET...]
#                                                    build preset fuzz (build-fuzz), fuzz each target (default:
#                                                    all) for 10 s, SECONDS, or N executions
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
FUZZ_TARGETS=(scene_toml template_csv stl cordem_export liggghts edem tracking_csv conditions_csv measurements_csv parameters_toml)

symbolizer() {
  for s in llvm-symbolizer-14 llvm-symbolizer; do
    command -v "$s" >/dev/null && { command -v "$s"; return; }
  done
}

run_asan() {
  cmake --preset asan
  cmake --build --preset asan -j "$JOBS"
  # The slow rig solves take hours under the sanitizers; they run in the normal build (make test).
  ctest --preset asan -LE 'slow|mpi' -j "$JOBS" "$@"
  # Open MPI 4.1 leaves allocations of its own (some from components it has already unloaded, so they cannot be
  # suppressed by name) at exit, which LeakSanitizer reports: the MPI tests run with every check but that one.
  if ctest --test-dir build-asan -N -L mpi | grep -q "Total Tests: [1-9]"; then
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-asan -L mpi --output-on-failure --timeout 1200 "$@"
  fi
}

run_fuzz() {
  local limit=(-max_total_time=10) label="10 s"
  local targets=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --long) limit=(-max_total_time="$2"); label="$2 s"; shift 2 ;;
      --runs) limit=(-runs="$2"); label="$2 runs"; shift 2 ;;
      *) targets+=("$1"); shift ;;
    esac
  done
  [ ${#targets[@]} -eq 0 ] && targets=("${FUZZ_TARGETS[@]}")
  cmake --preset fuzz
  # Only the targets: the CLI and its commands are not needed here.
  cmake --build --preset fuzz -j "$JOBS" --target "${targets[@]/#/fuzz_}"
  local sym
  sym=$(symbolizer || true)
  [ -n "$sym" ] && export ASAN_SYMBOLIZER_PATH="$sym"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  local failed=0
  for t in "${targets[@]}"; do
    local seeds="tests/fuzz/corpus/$t" work="build-fuzz/corpus/$t" artifacts="build-fuzz/artifacts/$t"
    local log="build-fuzz/logs/$t.log"
    [ -d "$seeds" ] || { echo "unknown fuzz target '$t' (no $seeds)" >&2; exit 2; }
    mkdir -p "$work" "$artifacts" "$(dirname "$log")"
    echo "== fuzz $t ($label)"
    # New inputs go to the build tree's corpus; the committed seeds stay as they are.
    local start=$SECONDS rc=0
    "build-fuzz/tests/fuzz/fuzz_$t" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "$seeds" >"$log" 2>&1 || rc=$?
    local runs
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    echo "   $t: ${runs:-?} executions in $((SECONDS - start)) s, exit status $rc (log: $log)"
    if [ $rc -ne 0 ]; then
      failed=1
      grep -E "ERROR: |SUMMARY: |runtime error|uncaught exception|Test unit written" "$log" | head -20 || true
    fi
  done
  [ $failed -eq 0 ] || { echo "fuzzing found problems; reproduce with build-fuzz/tests/fuzz/fuzz_TARGET ARTIFACT" >&2; exit 1; }
}

case "${1:-}" in
  asan) shift; run_asan "$@" ;;
  fuzz) shift; run_fuzz "$@" ;;
  *) echo "usage: $0 asan [CTEST_ARGS...] | fuzz [--long SECONDS | --runs N] [TARGET...]" >&2; exit 2 ;;
esac
