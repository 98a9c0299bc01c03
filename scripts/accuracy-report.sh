#!/bin/sh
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
dev=${MCV_DEV_DATA:-"$root/../shared/data/dev"}
command -v gnuplot >/dev/null || { echo "accuracy-report: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
[ -d "$build" ] || meson setup "$build" "$root"
ninja -C "$build" tools/mcv-accuracy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dev_args=""
[ -f "$dev/ground_truth.json" ] && dev_args="--dev $dev"
# shellcheck disable=SC2086
"$build/tools/mcv-accuracy" --out "$work" $dev_args "$@"
mkdir -p "$root/docs/images"
cd "$work"
gnuplot <<'GP'
set terminal pngcairo size 900,600 font ",11"
set logscale xy
set grid
set key bottom left
set xlabel "N (points drawn)"
set output "accuracy-error.png"
set title "Mean absolute relative error, ball, exact masks (100 runs per N)"
set ylabel "mean |V - ref| / ref (%)"
plot "ball.dat" u 1:2 w lp lw 2 t "paper's Table 3 (vs exact, real ball)", \
     "" u 4:6 w lp t "paper's method, ours (vs hull)", \
     "" u 8:10 w lp t "random, tight box (vs hull)", \
     "" u 12:14 w lp lw 2 t "Sobol' Owen, tight box, R=8 (vs hull)", \
     "" u 16:18 w lp t "Sobol' Owen, tight box, R=4 (vs hull)", \
     "" u 20:22 w lp t "Sobol' Owen, tight box, R=2 (vs hull)", \
     "" u 12:(0.36*(100000/$12)**0.5) w l dt 2 t "N^-1/2", \
     "" u 12:(0.05*(100000/$12)**(5.0/6)) w l dt 3 t "N^-5/6"
set output "accuracy-cv.png"
set title "Coefficient of variation, ball, exact masks (100 runs per N)"
set ylabel "CV (%)"
plot "ball.dat" u 1:3 w lp lw 2 t "paper's Table 3", \
     "" u 4:7 w lp t "paper's method, ours", \
     "" u 8:11 w lp t "random, tight box", \
     "" u 12:15 w lp lw 2 t "Sobol' Owen, tight box, R=8", \
     "" u 16:19 w lp t "Sobol' Owen, tight box, R=4", \
     "" u 20:23 w lp t "Sobol' Owen, tight box, R=2", \
     0.05 w l dt 2 t "goal 0.05 %"
set output "accuracy-carving.png"
set title "Space carving (voxel centres), ball, exact masks"
set xlabel "voxels"
set ylabel "|V - hull| / hull (%)"
plot "carving.dat" u 1:($2 > 0 ? $2 : 1e-4) w lp lw 2 t "paper's box", \
     "" u 1:($3 > 0 ? $3 : 1e-4) w lp lw 2 t "tight box"
GP
cp accuracy-error.png accuracy-cv.png accuracy-carving.png "$root/docs/images/"
cp ACCURACY.md "$root/docs/ACCURACY.md"
echo "accuracy-report: wrote docs/ACCURACY.md and docs/images/accuracy-*.png"
