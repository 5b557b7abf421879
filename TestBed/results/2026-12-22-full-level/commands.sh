#!/usr/bin/env bash
# The runs behind README.md (main 1b810dd): CPU back end, 2 threads. B = build/Tools, S = the
# shared data folder, R = the case folders (the `sim` lines at the top of
# ../2026-12-22-delivered/commands.sh make them), C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/sweep}
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
$B/disc-report/disc-report --out $C/paper-peers $cases --identity on --threads 2
$B/disc-report/disc-report --out $C/paper-peers-before $cases --identity on --threads 2 --full-level-stop-window 0
$B/disc-report/disc-report --out $C/small --size small --seeds 1,2 --peers none --identity on --threads 2
$B/disc-report/disc-report --out $C/small-before --size small --seeds 1,2 --peers none --identity on --threads 2 \
  --full-level-stop-window 0
$B/disc-report/disc-report --out $C/real --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 --peers none
# The CPU time, on the idle machine.
for w in 0 20; do
  for c in phantom-seed1 phantom-seed2; do
    $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/t-$c --device cpu \
      --full-level-stop-window $w 2>&1 | grep -E "^seconds|^level"
  done
done
# On the device machine (gpu/): run-gpu-checks.sh with SKIP_BASELINE=1 --sizes 256x256x68,512x512x136.
