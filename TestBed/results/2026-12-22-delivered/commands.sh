#!/usr/bin/env bash
# The runs behind TestBed/results/2026-12-22-delivered/README.md (main 872ce55 and after): CPU back
# end, 2 threads, on the 2-core machine. B = build/Tools, S = the shared data folder, R = the case
# folders (made below, as in 2026-12-18-fov-margin/commands.sh and 2026-12-18-stopping/commands.sh),
# C = a scratch folder.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/cap}
sim() { n=$1; shift; $B/disc-simulate/disc-simulate --out $R/$n "$@" --no-dicom --threads 2 --quiet; }
sim phantom-seed1 --seed 1
sim phantom-seed2 --seed 2
sim pelvic-seed3 --seed 3 --ct $S/pelvic-ref-002 --flexion 0
sim pancreas-seed4 --seed 4 --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0
sim small-pelvic-seed3 --size small --seed 3 --ct $S/pelvic-ref-002 --flexion 0
sim small-pancreas-seed4 --size small --seed 4 --ct $S/pancreas-ct-cbct-001/planning-ct --flexion 0

# 1. The soft-tissue scores of every case (disc-register's log; one iteration is enough).
for c in phantom-seed1 phantom-seed2 pelvic-seed3 pancreas-seed4 small-pelvic-seed3 small-pancreas-seed4; do
  $B/disc-register/disc-register --ct $R/$c/ct.mha --cbct $R/$c/cbct.mha --out $C/q-$c --device cpu \
    --max-iterations 1 --levels 1 2>&1 | grep -E "soft-tissue|correction at"
done
$B/disc-register/disc-register --ct $S/pancreas-ct-cbct-001/planning-ct --cbct $S/pancreas-ct-cbct-001/cbct-cb07 \
  --out $C/q-cb07 --device cpu --max-iterations 1 --levels 1 2>&1 | grep -E "soft-tissue|correction at"

# 2. The real pair with the new default (real-kept/; the rigid stage's result is in
#    2026-12-18-stopping/real-after/), and the paper-size cases with the identity runs (paper-kept/).
$B/disc-report/disc-report --out $C/real-kept --seeds none --real $S/pancreas-ct-cbct-001 --threads 2
$B/disc-report/disc-report --out $C/paper-kept --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity on --threads 2 --peers none
$B/disc-report/disc-report --out $C/small-kept --size small --seeds 1,2 --case $R/small-pelvic-seed3 \
  --case $R/small-pancreas-seed4 --peers none --identity on --threads 2

# 3. From the delivered alignment: more levels and other field smoothing on the real pair.
for cfg in "levels3 --levels 3" "sigma2 --sigma 2" "sigma4 --sigma 4"; do
  set -- $cfg; n=$1; shift
  $B/disc-report/disc-report --out $C/real-$n --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 "$@"
done
# ... and field smoothing 2 on the paper-size cases (a default changes only where every case gains).
$B/disc-report/disc-report --out $C/paper-sigma2 --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity off --threads 2 --peers none --sigma 2

# 4. Speed: the fill's candidate search (6efc35d; bench-fill.txt) and then the kept full-resolution
#    level (bench-spare-level.txt) against 872ce55 built beside it (BASE = that tree's build
#    folder), twice each, alternating; then DISC beside elastix.
for round in 1 2; do
  for b in ${BASE:-/work/base-tree/build} build; do
    $b/Tools/disc-bench/disc-bench --sizes 256x256x68 --no-cuda --threads 2 --repeat 1
  done
done
$B/disc-report/disc-report --out $C/elastix-timing --case $R/phantom-seed1 --case $R/phantom-seed2 --peers elastix \
  --identity off --threads 2
# (elastix-timing-2/: the same command after the kept full-resolution level.)
# 5. The last version with every peer (paper-peers/).
$B/disc-report/disc-report --out $C/paper-peers --case $R/phantom-seed1 --case $R/phantom-seed2 \
  --case $R/pelvic-seed3 --case $R/pancreas-seed4 --identity on --threads 2
