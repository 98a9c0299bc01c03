#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Runs the libFuzzer targets of tests/fuzz for SECONDS each:
#
#   scripts/fuzz.sh SECONDS [TARGET...]     (targets: calibration segmentation
#                                            measure mesh chessboard fit_input)
#
# Installs Debian's clang if missing, sets up and builds build-fuzz (clang,
# -Dfuzzing=enabled, AddressSanitizer and UndefinedBehaviorSanitizer, every
# object of lib/ instrumented for coverage), and runs each target on a copy
# of its seed corpus and regressions (build-fuzz/fuzz-corpus/<target>/, so
# the tree's corpus is not flooded). Prints one line per target: runs,
# executions per second, result. Exits non-zero on any crash, leak, timeout
# (10 s per input) or out-of-memory (2 GB); the input that caused it is in
# build-fuzz/crashes/<target>/ and the target's output in
# build-fuzz/fuzz-logs/<target>.log. Replay one with
#   build-fuzz/tests/fuzz/fuzz_<target> build-fuzz/crashes/<target>/crash-...
# and, once fixed, copy it into tests/fuzz/regressions/<target>/.
#
# MCV_FUZZ_BUILD (default build-fuzz) and MCV_FUZZ_JOBS (default 2) change
# the build directory and the build's parallelism; MCV_FUZZ_ARGS adds
# libFuzzer flags (e.g. "-fork=1 -ignore_crashes=1" to keep going past a
# known crash and collect the others).
set -euo pipefail

ALL_TARGETS=(calibration segmentation measure mesh chessboard fit_input)

usage() {
  echo "usage: $0 SECONDS [TARGET...]   (targets: ${ALL_TARGETS[*]})" >&2
  exit 2
}
[ $# -ge 1 ] || usage
SECONDS_EACH=$1
shift
[[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] && [ "$SECONDS_EACH" -gt 0 ] || usage
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL_TARGETS[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL_TARGETS[*]} " == *" $t "* ]] || { echo "fuzz: unknown target $t" >&2; usage; }
done

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BUILD=${MCV_FUZZ_BUILD:-build-fuzz}
JOBS=${MCV_FUZZ_JOBS:-2}

# Debian's clang and its runtime libraries (libFuzzer, the sanitizers).
. "$ROOT/scripts/deps.sh"
missing_packages clang libclang-rt-14-dev
[ ${#missing[@]} -eq 0 ] || install_packages fuzz "${missing[@]}"

if [ ! -f "$BUILD/build.ninja" ]; then
  # UBSan stops at the first report, so libFuzzer keeps the input.
  CC=clang CXX=clang++ meson setup "$BUILD" \
    -Dfuzzing=enabled -Dtests=disabled -Dbenchmarks=disabled \
    -Db_sanitize=address,undefined -Db_lundef=false \
    -Dc_args=-fno-sanitize-recover=undefined -Dcpp_args=-fno-sanitize-recover=undefined
fi
ninja -C "$BUILD" -j"$JOBS" $(printf 'tests/fuzz/fuzz_%s ' "${TARGETS[@]}")

# Longest input libFuzzer makes up, per target (frames and images need
# more than its default of 4 kB; the others follow their corpus).
max_len() {
  case $1 in
    segmentation) echo 65536 ;;
    chessboard) echo 81920 ;;
    *) echo 0 ;;
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
failed=0
printf '%-14s %12s %10s  %s\n' target runs exec/s result
for t in "${TARGETS[@]}"; do
  work="$BUILD/fuzz-corpus/$t"
  crashes="$BUILD/crashes/$t"
  log="$BUILD/fuzz-logs/$t.log"
  mkdir -p "$work" "$crashes" "$(dirname "$log")"
  for seeds in "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t"; do
    [ -d "$seeds" ] && cp -n "$seeds"/* "$work"/ 2>/dev/null || true
  done
  before=$(ls "$crashes" | wc -l)
  rc=0
  "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
    -max_len="$(max_len "$t")" -print_final_stats=1 -artifact_prefix="$crashes/" \
    ${MCV_FUZZ_ARGS:-} "$work" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [ -z "$runs" ]; then  # -fork: the parent's progress lines "#RUNS: cov: ..."
    runs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)
    [ -n "$runs" ] && speed=$(( runs / SECONDS_EACH ))
  fi
  found=$(( $(ls "$crashes" | wc -l) - before ))
  new=$(ls -t "$crashes" | head -n "$found" | head -1)
  if [ "$rc" -eq 0 ] && [ "$found" -eq 0 ]; then
    result="clean ${SECONDS_EACH} s"
  else
    failed=1
    kind=$(grep -m1 -oE "ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer): [a-zA-Z-]+|runtime error|check failed|out-of-memory|timeout" "$log" || echo "exit $rc")
    result="FAILED ($kind; $found new in $crashes) ${new:+$crashes/$new}; see $log"
  fi
  printf '%-14s %12s %10s  %s\n' "$t" "${runs:-?}" "${speed:-?}" "$result"
done
exit $failed
