#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Plots of the Google Benchmark results for docs/PERFORMANCE.md:
#   benches/plot-perf.sh KERNEL_JSON SEGMENT_JSON OUT_DIR
# (the JSON files from --benchmark_out=... --benchmark_out_format=json with
# --benchmark_repetitions, whose medians are plotted). Needs python3 and
# gnuplot (Debian: gnuplot-nox); only for regenerating the committed PNGs.
set -euo pipefail
kernel="$1"; segment="$2"; out="$3"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
python3 - "$kernel" "$segment" "$tmp" <<'PY'
import json, sys, re
kernel, segment, tmp = sys.argv[1:4]
def medians(path):
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            rows[b["run_name"]] = b
    return rows
k = medians(kernel); s = medians(segment)
def ms(b): return b["cpu_time"] / (1e3 if b["time_unit"] == "us" else 1.0)
with open(tmp + "/n.dat", "w") as f:
    f.write("# N baseline reference_random reference_sobol kernel_random kernel_sobol (ms CPU)\n")
    for n in (10000, 100000, 1000000):
        f.write("%d %g %g %g %g %g\n" % (n,
            ms(k["BM_Baseline/N:%d/scale%%:100" % n]),
            ms(k["BM_Reference/sampler:0/N:%d" % n]), ms(k["BM_Reference/sampler:1/N:%d" % n]),
            ms(k["BM_Kernel/sampler:0/N:%d/threads:1/real_time" % n]),
            ms(k["BM_Kernel/sampler:1/N:%d/threads:1/real_time" % n])))
with open(tmp + "/size.dat", "w") as f:
    f.write("# megapixels baseline_ms kernel_ms segment_bgrx_ms segment_i420_ms\n")
    for sc in (50, 100, 150, 200):
        mp = 1280 * 720 * (sc / 100.0) ** 2 / 1e6
        f.write("%g %g %g %g %g\n" % (mp,
            ms(k["BM_Baseline/N:100000/scale%%:%d" % sc]),
            ms(k["BM_KernelImageSize/scale%%:%d" % sc]),
            ms(s["BM_Segment/format:1/background:1/scale%%:%d" % sc]),
            ms(s["BM_Segment/format:2/background:1/scale%%:%d" % sc])))
PY
gnuplot <<GP
set terminal pngcairo size 800,500 font "sans,11" noenhanced
set grid
set key top left
set output "$out/perf-time-vs-n.png"
set title "Monte Carlo count of one frame set (five 1280x720 views), one core"
set xlabel "points N"; set ylabel "CPU time (ms)"
set logscale xy
plot "$tmp/n.dat" u 1:2 w lp lw 2 t "baseline (float loop, mt19937_64)", \
     "" u 1:3 w lp t "reference estimator, random", "" u 1:4 w lp t "reference estimator, sobol", \
     "" u 1:5 w lp lw 2 t "kernel, random", "" u 1:6 w lp lw 2 t "kernel, sobol"
set output "$out/perf-time-vs-image-size.png"
set title "Cost against image size (N = 1e5; segmentation with background, per frame)"
set xlabel "megapixels per view"; set ylabel "CPU time (ms)"
unset logscale; set logscale y
plot "$tmp/size.dat" u 1:2 w lp lw 2 t "baseline count, five views", "" u 1:3 w lp lw 2 t "kernel count (sobol), five views", \
     "" u 1:4 w lp t "segmentation, one BGRx frame", "" u 1:5 w lp t "segmentation, one I420 frame"
GP
cat "$tmp/n.dat" "$tmp/size.dat"
echo "wrote $out/perf-time-vs-n.png $out/perf-time-vs-image-size.png"
