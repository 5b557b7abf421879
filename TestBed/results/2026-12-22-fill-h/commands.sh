#!/usr/bin/env bash
# The runs behind README.md (main d959d31 with --fill-h, then 83f4079 with the new default): CPU
# back end, 2 threads, one at a time. B = build/Tools, S = the shared data folder, R = the case
# folders (the `sim` lines at the top of ../2026-12-22-delivered/commands.sh make them),
# C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/fh}
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
for h in 50 70 35; do
  $B/disc-report/disc-report --out $C/paper-h$h $cases --identity on --threads 2 --peers none --fill-h $h
  $B/disc-report/disc-report --out $C/small-h$h --size small --seeds 1,2 --peers none --identity on \
    --threads 2 --fill-h $h
  $B/disc-report/disc-report --out $C/real-h$h --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
    --peers none --fill-h $h
done
# At 83f4079 (FillH 50 by default), every peer:
$B/disc-report/disc-report --out $C/paper-peers-83f4079 $cases --identity on --threads 2
# The small real-CT cases with FillH 50 and 100 (small-real-h50/, small-real-h100/):
for h in 50 100; do
  $B/disc-report/disc-report --out $C/small-real-h$h --case $R/small-pelvic-seed3 --case $R/small-pancreas-seed4 \
    --identity on --threads 2 --peers none --fill-h $h
done
