#!/bin/sh
# bench_cli.sh - issue 5's figure: `panelcut extract` on a 3500x5000 scan with
# 3 clicks, wall time (decode, scale search, extraction, JSON) as a user runs
# it. The scan: ../shared/patterns-dev/charlie-m36-multi1.png (3092x4364, 150
# dpi, 8 panels, title block, legend) padded to 3500x5000 with its paper grey
# (bench/pad_png.c); the clicks: three of its panels' ground-truth clicks.
# Prints each run and the median of RUNS (default 7) per mode: the default
# (--jobs = online processors), --jobs 1, and --dpi 150 (no test-box search).
# usage: sh bench/bench_cli.sh [BUILD_DIR]   (after `make`)
B=${1:-build}
RUNS=${RUNS:-7}
SRC=${SHEET_SRC:-../shared/patterns-dev/charlie-m36-multi1.png}
SHEET=$B/bench-sheet-3500x5000.png
AT="--at 1651,1849 --at 2529,690 --at 581,2154"
set -e
[ -x "$B/panelcut" ] || { echo "build $B/panelcut first (make)"; exit 1; }
${CC:-cc} -std=c99 -O2 -isystem ${STB_INCLUDE:-/usr/include/stb} bench/pad_png.c -lm -o "$B/pad_png"
[ -f "$SHEET" ] || "$B/pad_png" "$SRC" 3500 5000 "$SHEET"
echo "machine: $(nproc) cpus, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
for mode in "" "--jobs 1" "--dpi 150"; do
  ts=""
  i=0
  while [ $i -lt "$RUNS" ]; do
    t=$( { /usr/bin/time -f "%e" "$B/panelcut" extract "$SHEET" $AT $mode -q -o "$B/bench-cli.json"; } 2>&1 )
    ts="$ts $t"; i=$((i + 1))
  done
  med=$(echo $ts | tr ' ' '\n' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  echo "extract 3 clicks ${mode:-(default)}: median $med s  (runs:$ts)"
done
