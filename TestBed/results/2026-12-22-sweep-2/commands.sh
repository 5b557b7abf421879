#!/usr/bin/env bash
# The runs behind README.md (the tree at 9cabeb0, before FullLevelStopWindow existed: with a later
# build every run needs --full-level-stop-window 0, which paper() adds): CPU back end, 2 threads,
# two reports at a time on the 2-core machine. B = build/Tools, R = the case folders (the `sim` lines at the top of
# ../2026-12-22-delivered/commands.sh make them), C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} R=${R:-/tmp/acc2} C=${C:-/tmp/sweep}
paper() { n=$1; shift; $B/disc-report/disc-report --out $C/$n --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity on --threads 2 --peers none --full-level-stop-window 0 "$@"; }

paper sigma4 --sigma 4
paper levels3 --levels 3
paper patch221 --patch-radius 2,2,1
paper patch222 --patch-radius 2,2,2
paper window15 --stop-window 15
paper window20 --stop-window 20
# The full level's window alone was a throwaway patch then; now the parameter:
paper full-window20 --full-level-stop-window 20
paper full-window30 --full-level-stop-window 30
# Field decay was a throwaway patch of Engine/backends/cpu/CpuDemons.cpp's SmoothField: after
# GaussianKernel(sigma), every weight times cbrt(1 - atof(getenv("DISC_DECAY"))). With it built:
#   DISC_DECAY=0.02 paper decay02
#   DISC_DECAY=0.05 paper decay05
