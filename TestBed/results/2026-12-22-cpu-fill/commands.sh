#!/usr/bin/env bash
# The runs behind README.md: CPU back end, 2 threads, on the 2-core machine, idle. B = build/Tools,
# S = the shared data folder, R = the case folders (the `sim` lines at the top of
# ../2026-12-22-delivered/commands.sh make them), C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/w30}
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
# Timings, one build at a time.
for w in 20 30; do
  for c in phantom-seed1 phantom-seed2; do
    $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/t-$c --device cpu \
      --full-level-stop-window $w 2>&1 | grep -E "^seconds|^level"
  done
done
$B/disc-bench/disc-bench --sizes 256x256x68 --repeat 1 --no-cuda --threads 2 > cpu-bench-256.txt
$B/disc-bench/disc-bench --sizes 512x512x136 --repeat 1 --no-cuda --threads 2 --cpu-max-voxels 40000000 \
  > cpu-bench-512.txt
# Every peer (paper-peers-2d51d88/), and the window of 30 / 25 on the small cases and CB07.
$B/disc-report/disc-report --out $C/paper-peers-2d51d88 $cases --identity on --threads 2
for w in 30 25; do
  $B/disc-report/disc-report --out $C/small-window$w --size small --seeds 1,2 --peers none --identity on \
    --threads 2 --full-level-stop-window $w
done
$B/disc-report/disc-report --out $C/real-window30 --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
  --peers none --full-level-stop-window 30
# On the device machine: gpu/ is `SKIP_BASELINE=1 run-gpu-checks.sh OUT --sizes 256x256x68,512x512x136
# --repeat 2` at 2d51d88; gpu-stock/ the same without SKIP_BASELINE and with
# `git archive 2d51d88 --prefix=gpu-baseline/ | tar -x`, then run-gpu-end-to-end.sh with REPEAT=2 and
# SIMULATE_ARGS="--model analytic" on the bundle of make-device-bundle.sh.
