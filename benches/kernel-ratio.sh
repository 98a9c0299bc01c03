#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The kernel's speed-up over the baseline loop as ratios measured in one run:
# the repetitions of the baseline and of the kernel (both samplers, one
# thread, Prepare included) run in random interleaved order, so load that
# comes and goes on a shared machine weighs on both alike; prints the
# minimum and the median CPU time of each and the ratios.
#
#   benches/kernel-ratio.sh [BUILD_DIR] [N] [REPETITIONS]
#
# BUILD_DIR defaults to build, N to 1000000, REPETITIONS to 9.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
n="${2:-1000000}"
reps="${3:-9}"
echo "load $(cut -d' ' -f1-3 /proc/loadavg), N = $n, $reps repetitions"
"$build/benches/mcv-bench-kernel" \
  --benchmark_filter="BM_Baseline/N:$n/scale%:100\$|BM_Kernel/sampler:./N:$n/threads:1/" \
  --benchmark_min_time=0.1 --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_format=json 2>/dev/null |
python3 -c '
import json, sys, statistics as st
runs = {}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("run_type") == "iteration":
        runs.setdefault(b["run_name"], []).append(b["cpu_time"] / (1e3 if b["time_unit"] == "us" else 1.0))
base = next(v for k, v in runs.items() if "Baseline" in k)
print("%-48s %10s %10s %10s %10s" % ("benchmark", "min ms", "median ms", "x (min)", "x (median)"))
for k, v in runs.items():
    print("%-48s %10.2f %10.2f %10.2f %10.2f" % (k, min(v), st.median(v), min(base) / min(v), st.median(base) / st.median(v)))
'
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
