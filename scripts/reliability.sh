#!/usr/bin/env bash
# Reliability checks (docs/reliability.md): the unit suite under AddressSanitizer + UBSan, and the libFuzzer
# targets of every reader. Any failure, sanitizer report or fuzzing finding makes the script fail.
#
#   scripts/reliability.sh asan [CTEST_ARGS...]      build preset asan (build-asan), run ctest -LE slow under it
#   scripts/reliability.sh fuzz [--long SECONDS | --runs N] [TARGET...]
#                                                    build preset fuzz (build-fuzz), fuzz each target (default:
#                                                    all) for 10 s, SECONDS, or N executions
#   scripts/reliability.sh fuzz-keep TARGET...        minimise a target's work corpus into tests/fuzz/kept/TARGET.tar.xz
#   scripts/reliability.sh soak [scene|campaign] [--spheres N] [--steps N] [--conditions N] [--build DIR] [--model SPEC]
#                                                    under preset asan (or DIR's cordem): a 10,000-sphere scene for
#                                                    1e5 steps and a campaign of 20 conditions, RSS sampled over
#                                                    time, leaks, NaN (hours on a small machine: not part of CI)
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
    # The corpus a long run grew (minimised, tests/fuzz/kept/TARGET.tar.xz) is where a fresh work corpus starts.
    if [ -f "tests/fuzz/kept/$t.tar.xz" ] && [ -z "$(ls -A "$work")" ]; then tar -xJf "tests/fuzz/kept/$t.tar.xz" -C "$work"; fi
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

# Samples the resident set size of PID every SOAK_SAMPLE_S seconds into CSV (elapsed_s,rss_kb) until it exits.
sample_rss() {
  local pid=$1 csv=$2 start=$SECONDS
  echo "elapsed_s,rss_kb" >"$csv"
  while kill -0 "$pid" 2>/dev/null; do
    local rss
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
    [ -n "$rss" ] && echo "$((SECONDS - start)),$rss" >>"$csv"
    sleep "${SOAK_SAMPLE_S:-10}"
  done
}

# Growth of the RSS samples: the median of the last third against the median of the middle third (the first third
# holds the start-up: allocation of the grid and contact arrays, the sanitizer's quarantine filling up; medians, as
# the last sample or two see the final outputs being built in memory, e.g. checkpoint.json).
rss_report() {
  python3 - "$1" <<'PY'
import csv, statistics, sys
rows = [(int(r["elapsed_s"]), int(r["rss_kb"])) for r in csv.DictReader(open(sys.argv[1]))]
if len(rows) < 6:
    print(f"   rss: {len(rows)} samples, too few to judge growth"); sys.exit(0)
n = len(rows); mid = [r[1] for r in rows[n // 3: 2 * n // 3]]; last = [r[1] for r in rows[2 * n // 3:]]
m, l = statistics.median(mid), statistics.median(last)
growth = (l - m) / m
print(f"   rss: {n} samples over {rows[-1][0]} s; first {rows[0][1] / 1024:.1f} MiB, median of the middle third "
      f"{m / 1024:.2f} MiB, of the last third {l / 1024:.2f} MiB (growth {100 * growth:+.2f} %), "
      f"peak {max(r[1] for r in rows) / 1024:.1f} MiB")
sys.exit(1 if growth > 0.05 else 0)
PY
}

run_soak() {
  local what=all spheres=10000 steps=100000 conditions=20 build="" model=dem:mode=direct
  while [ $# -gt 0 ]; do
    case "$1" in
      scene|campaign) what=$1; shift ;;
      --build) build=$2; shift 2 ;;
      --model) model=$2; shift 2 ;;
      --spheres) spheres=$2; shift 2 ;;
      --steps) steps=$2; shift 2 ;;
      --conditions) conditions=$2; shift 2 ;;
      *) echo "soak: unknown argument '$1'" >&2; exit 2 ;;
    esac
  done
  # --build DIR: the cordem of an existing build instead of preset asan (memory and NaN only: no leak check).
  if [ -z "$build" ]; then
    cmake --preset asan
    cmake --build --preset asan -j "$JOBS" --target cordem
    build=build-asan
  fi
  local dir=$build/soak cordem=$build/bin/cordem failed=0
  mkdir -p "$dir"
  # Leaks are reported (and fail the exit status) at exit; CORDEM_VALIDATE (on in this preset) makes a NaN or
  # infinity in any body or contact an error at the step it appears. A small quarantine of freed memory (ASan's
  # default holds 256 MB) lets the RSS samples level off, so growth over time means growth.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:quarantine_size_mb=16
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  if [ "$what" != campaign ]; then
    python3 - "$spheres" "$steps" >"$dir/scene.toml" <<'PY'
import math, sys
n, steps = int(sys.argv[1]), int(sys.argv[2])
r, dt = 1e-3, 2e-6  # dt: 21 % of the Rayleigh step of a 1 mm maize sphere
side = math.ceil(n ** (1 / 3))
gap = 2.2 * r
print(f"""# Soak: {n} maize spheres of {r * 1e3:g} mm dropped as a loose lattice into a steel box; {steps} steps.
[simulation]
duration = {steps * dt!r}
time_step = {dt!r}
gravity = [0.0, 0.0, -9.81]
threads = 1
[materials.maize]
density = 1164.0
poisson_ratio = 0.4
shear_modulus = 1.37e8
[materials.steel]
density = 7850.0
poisson_ratio = 0.28
shear_modulus = 8.1e10
[[interactions]]
materials = ["maize", "maize"]
restitution = 0.4
static_friction = 0.372
rolling_friction = 0.0607
[[interactions]]
materials = ["maize", "steel"]
restitution = 0.613
static_friction = 0.549
rolling_friction = 0.0311
[[walls]]
name = "bin"
type = "container"
material = "steel"
center = [0.0, 0.0, {side * gap / 2 + 0.01!r}]
size = [{side * gap + 2 * r!r}, {side * gap + 2 * r!r}, {side * gap + 0.02!r}]
open_top = true
[output]
interval = {steps * dt / 10!r}
trigger = "never"
""")
for k in range(n):
    i, j, l = k % side, (k // side) % side, k // (side * side)
    x, y, z = (i - (side - 1) / 2) * gap, (j - (side - 1) / 2) * gap, r * 1.5 + l * gap
    print(f"[[bodies]]\nradius = {r!r}\nmaterial = \"maize\"\nposition = [{x!r}, {y!r}, {z!r}]")
PY
    echo "== soak scene: $spheres spheres, $steps steps (log: $dir/scene.log)"
    local start=$SECONDS rc=0
    rm -rf "$dir/scene"
    "$cordem" simulate "$dir/scene.toml" --out "$dir/scene" >"$dir/scene.log" 2>&1 &
    local pid=$!
    sample_rss "$pid" "$dir/scene_rss.csv" &
    wait "$pid" || rc=$?
    wait
    echo "   exit status $rc after $((SECONDS - start)) s"
    [ $rc -eq 0 ] || { failed=1; grep -E "ERROR|SUMMARY|error" "$dir/scene.log" | head -20 || true; }
    rss_report "$dir/scene_rss.csv" || failed=1
    if grep -qi "nan\|inf" "$dir/scene/summary.json" "$dir/scene/bodies.csv" 2>/dev/null; then
      echo "   NaN or infinity in the outputs"; failed=1
    fi
  fi
  if [ "$what" != scene ]; then
    python3 - "$conditions" >"$dir/conditions.csv" <<'PY'
import sys
n = int(sys.argv[1])
print("impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev")
for k in range(n):  # angles 30-75 deg, speeds 0.7-1.1 m/s, CORs of the paper's range
    print(f"{30 + 45 * k / max(n - 1, 1):.2f},{0.7 + 0.4 * (k % 5) / 4:.2f},{0.30 + 0.2 * (k % 7) / 6:.3f},0.035")
PY
    echo "== soak campaign: $conditions conditions, model $model (log: $dir/campaign.log)"
    local start=$SECONDS rc=0
    rm -rf "$dir/campaign"
    "$cordem" calibrate --conditions "$dir/conditions.csv" --model "$model" --repeats 1 --golden-iterations 1 \
      --sweep-points 3 --bootstrap 50 --jobs 1 --progress none --out "$dir/campaign" >"$dir/campaign.log" 2>&1 &
    local pid=$!
    sample_rss "$pid" "$dir/campaign_rss.csv" &
    wait "$pid" || rc=$?
    wait
    echo "   exit status $rc after $((SECONDS - start)) s"
    [ $rc -eq 0 ] || { failed=1; grep -E "ERROR|SUMMARY|error" "$dir/campaign.log" | head -20 || true; }
    rss_report "$dir/campaign_rss.csv" || failed=1
    # A condition without a fixed point has empty values and its reason in cor_note; a NaN anywhere is a bug.
    if grep -qiw "nan" "$dir/campaign"/*.csv "$dir/campaign/summary.json" 2>/dev/null; then
      echo "   NaN in the campaign outputs"; failed=1
    fi
  fi
  [ $failed -eq 0 ] || { echo "soak found problems (logs in $dir)" >&2; exit 1; }
}

# Minimises each target's work corpus (libFuzzer -merge: the fewest inputs with the same coverage) and keeps it in
# the repository as tests/fuzz/kept/TARGET.tar.xz, which later runs start from.
run_fuzz_keep() {
  [ $# -gt 0 ] || { echo "usage: $0 fuzz-keep TARGET..." >&2; exit 2; }
  mkdir -p tests/fuzz/kept
  for t in "$@"; do
    local work="build-fuzz/corpus/$t" merged="build-fuzz/merged/$t"
    [ -d "$work" ] || { echo "no work corpus $work (run the fuzzer first)" >&2; exit 2; }
    rm -rf "$merged" && mkdir -p "$merged"
    "build-fuzz/tests/fuzz/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 "$merged" "$work" >"build-fuzz/logs/$t.merge.log" 2>&1
    tar -cJf "tests/fuzz/kept/$t.tar.xz" -C "$merged" --sort=name --owner=0 --group=0 --mtime=@0 .
    echo "   $t: $(ls "$merged" | wc -l) of $(ls "$work" | wc -l) inputs kept, $(du -k "tests/fuzz/kept/$t.tar.xz" | cut -f1) KiB"
  done
}

case "${1:-}" in
  asan) shift; run_asan "$@" ;;
  fuzz) shift; run_fuzz "$@" ;;
  fuzz-keep) shift; run_fuzz_keep "$@" ;;
  soak) shift; run_soak "$@" ;;
  *) echo "usage: $0 asan [CTEST_ARGS...] | fuzz [--long SECONDS | --runs N] [TARGET...] | fuzz-keep TARGET... | soak [scene|campaign] [--spheres N] [--steps N] [--conditions N] [--build DIR] [--model SPEC]" >&2; exit 2 ;;
esac
