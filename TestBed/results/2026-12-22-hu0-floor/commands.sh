#!/usr/bin/env bash
# The runs behind README.md (main 0fd7347 with --hu0-floor, then 399a0b6 with the new default):
# CPU back end, 2 threads. B = build/Tools, S = the shared data folder, R = the case folders (the
# `sim` lines at the top of ../2026-12-22-delivered/commands.sh make them), C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/fh}
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
small_real="--case $R/small-pelvic-seed3 --case $R/small-pancreas-seed4"
for f in 100 150 125; do
  $B/disc-report/disc-report --out $C/paper-floor$f $cases --identity on --threads 2 --peers none --hu0-floor $f
done
for f in 100 125; do
  $B/disc-report/disc-report --out $C/small-floor$f --size small --seeds 1,2 --peers none --identity on \
    --threads 2 --hu0-floor $f
done
$B/disc-report/disc-report --out $C/small-real-floor100 $small_real --identity on --threads 2 --peers none \
  --hu0-floor 100
$B/disc-report/disc-report --out $C/real-floor100 --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
  --peers none --hu0-floor 100
# The HU0 of each case: disc-register ... --max-iterations 1 --levels 1 | grep dHU
# At 399a0b6 (HU0Floor 100 by default), every peer:
$B/disc-report/disc-report --out $C/paper-peers-399a0b6 $cases --identity on --threads 2
