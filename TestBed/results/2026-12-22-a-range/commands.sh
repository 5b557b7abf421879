#!/usr/bin/env bash
# The runs behind TestBed/results/2026-12-22-a-range/README.md (main 1967a8d, then 58b0f9c for the
# last three): CPU back end, 2 threads, on the 2-core machine (at times two reports side by side).
# B = build/Tools, S = the shared data folder, R = the case folders (the `sim` lines at the top of
# ../2026-12-22-delivered/commands.sh make them), C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/sweep}
paper() { n=$1; shift; $B/disc-report/disc-report --out $C/$n --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity on --threads 2 --peers none "$@"; }

# 1. The sweep on the four paper-size cases, before the default changed (sweep/*.json).
paper dt10 --diff-threshold 10
paper fillh50 --fill-h 50
paper ctblur1 --ct-blur 1
paper ctblur2 --ct-blur 2
for r in 0.5:2 0.25:2 0.1:2 0.02:2 0.1:3 0.1:4 0.25:4; do
  lo=${r%:*} hi=${r#*:}
  paper a$lo-$hi --a-min-factor $lo --a-max-factor $hi
done
paper a0.25-2-h50 --a-min-factor 0.25 --a-max-factor 2 --fill-h 50
paper a0.1-2-h50 --a-min-factor 0.1 --a-max-factor 2 --fill-h 50

# 2. The real pair and the small cases with the candidates (real-*.json, small-a0.1-2/).
for r in 0.25:2 0.1:2; do
  lo=${r%:*} hi=${r#*:}
  $B/disc-report/disc-report --out $C/real-a$lo-$hi --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
    --peers none --a-min-factor $lo --a-max-factor $hi
done
$B/disc-report/disc-report --out $C/real-a0.1-2-h50 --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
  --peers none --a-min-factor 0.1 --a-max-factor 2 --fill-h 50
$B/disc-report/disc-report --out $C/small-a0.1-2 --size small --seeds 1,2 --case $R/small-pelvic-seed3 \
  --case $R/small-pancreas-seed4 --peers none --identity on --threads 2 --a-min-factor 0.1 --a-max-factor 2

# 3. The new default (58b0f9c) with every peer (paper-peers/).
$B/disc-report/disc-report --out $C/paper-peers --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity on --threads 2

# 4. The rigid stage's seconds with the faster soft-tissue comparison (disc-register's log).
for c in phantom-seed1 phantom-seed2; do
  $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/q-$c --device cpu \
    --max-iterations 1 --levels 1 2>&1 | grep -E "^rigid:|soft-tissue|seconds"
done
$B/disc-bench/disc-bench --pipeline --seeds 2 --pipeline-deformable
