#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Regenerates docs/ACCURACY.md and docs/images/accuracy-*.png: builds
# tools/mcv-accuracy, runs it (the exact-mask simulation of the paper's
# Table 3, the shapes, and the development renders when present), and plots
# its data with gnuplot (apt-get install gnuplot-nox).
#
#   scripts/accuracy-report.sh [BUILD_DIR] [--runs N] [--quick]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
[ $# -gt 0 ] && shift
dev=${MCV_DEV_DATA:-}
command -v gnuplot >/dev/null || { echo "accuracy-report: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
[ -d "$build" ] || meson setup "$build" "$root"
ninja -C "$build" tools/mcv-accuracy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dev_args=""
if [ -n "$dev" ] && [ -f "$dev/ground_truth.json" ]; then
  dev_args="--dev $dev"
else
  echo "accuracy-report: no development renders (MCV_DEV_DATA names their folder): their section is left out" >&2
fi
# shellcheck disable=SC2086
"$build/tools/mcv-accuracy" --out "$work" $dev_args "$@"
mkdir -p "$root/docs/images"
cd "$work"
# The six curves of ball.dat, one line each of a gnuplot plot command: the
# paper's Table 3 (columns 1:DY), then the five methods, x in columns 4, 8,
# ..., 20 and y DY columns after it; the Table's title and the methods' end
# in PAPER_NOTE and NOTE. Wide lines for the Table and for Sobol' R=8.
#   ball_curves DY PAPER_NOTE NOTE
ball_curves() {
  printf 'plot "ball.dat" u 1:%d w lp lw 2 t "paper'"'"'s Table 3%s", \\\n' "$1" "$2"
  x=4
  for title in "paper's method, ours" "random, tight box" "Sobol' Owen, tight box, R=8" \
      "Sobol' Owen, tight box, R=4" "Sobol' Owen, tight box, R=2"; do
    case $x in 12) width=" lw 2" ;; *) width="" ;; esac
    printf '     "" u %d:%d w lp%s t "%s%s", \\\n' "$x" $((x + $1)) "$width" "$title" "$3"
    x=$((x + 4))
  done
}
{
  cat <<'GP'
set terminal pngcairo size 900,600 font ",11"
set logscale xy
set grid
set key bottom left
set xlabel "N (points drawn)"
set output "accuracy-error.png"
set title "Mean absolute relative error, ball, exact masks (100 runs per N)"
set ylabel "mean |V - ref| / ref (%)"
GP
  ball_curves 2 " (vs exact, real ball)" " (vs hull)"
  cat <<'GP'
     "" u 12:(0.36*(100000/$12)**0.5) w l dt 2 t "N^-1/2", \
     "" u 12:(0.05*(100000/$12)**(5.0/6)) w l dt 3 t "N^-5/6"
set output "accuracy-cv.png"
set title "Coefficient of variation, ball, exact masks (100 runs per N)"
set ylabel "CV (%)"
GP
  ball_curves 3 "" ""
  cat <<'GP'
     0.05 w l dt 2 t "goal 0.05 %"
set output "accuracy-carving.png"
set title "Space carving (voxel centres), ball, exact masks"
set xlabel "voxels"
set ylabel "|V - hull| / hull (%)"
plot "carving.dat" u 1:($2 > 0 ? $2 : 1e-4) w lp lw 2 t "paper's box", \
     "" u 1:($3 > 0 ? $3 : 1e-4) w lp lw 2 t "tight box"
GP
} | gnuplot
cp accuracy-error.png accuracy-cv.png accuracy-carving.png "$root/docs/images/"
cp ACCURACY.md "$root/docs/ACCURACY.md"
echo "accuracy-report: wrote docs/ACCURACY.md and docs/images/accuracy-*.png"
