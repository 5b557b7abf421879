#!/usr/bin/env bash
# The runs behind README.md (seventh session, 2026-12-25, main f4e312c; the first registrations of the
# phantom seed 1 and the pelvic CT ran before f4e312c, every other run with f4e312c plus the one-division
# PatchCoefficients patch of ../2026-12-25-gpu/, which leaves the field error as it was): disc-register /
# disc-eval on the CPU, 2 cores. Cases in /tmp/acc2, simulated with the
# `sim` lines of ../2026-12-22-delivered/commands.sh. The prototype needs Debian's python3-scipy.
set -euo pipefail
mkdir -p build/Tools-copy
cp build/Tools/disc-register/disc-register build/Tools/disc-eval/disc-eval build/Tools-copy/
P=TestBed/results/2026-12-25-shading-from-deformed-ct/prototype
CASES="phantom-seed1 phantom-seed2 pelvic-seed3 pancreas-seed4"
for c in $CASES; do
  # The smooth correction estimated from the CT as a first DISC registration deformed it, then DISC again.
  for m in "20 offset" "25 offset" "20 offsetmean" "20 offsetsoft" "20 std" "40 std"; do
    set -- $m; $P/run1.sh $c $1 $2
  done
  $P/run1.sh $c 20 offset --mode demons   # plain demons on the corrected CBCT
  $P/run1.sh $c 20 std --mode demons
  $P/run0.sh $c 20 offset                 # the same correction from the rigidly aligned CT
  # The product's ShadingSigma 25, one registration; and (a throwaway patch, not in the tree) the
  # pipeline registering twice, the second time on the CBCT flattened by FlattenShading from the
  # first registration's deformed CT (--shading-passes 2).
  R=/tmp/acc2/$c O=/tmp/proto/out/$c
  build/Tools-copy/disc-register --ct $R/ct.mha --cbct $R/cbct.mha --out $O/shading25 --device cpu --shading-sigma 25
  build/Tools-copy/disc-eval --case $R --disc $O/disc --disc $O/shading25 > $O/eval-shading25.md
done
