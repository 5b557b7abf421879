#!/usr/bin/env bash
# The runs behind README.md (main df196f8; the runs marked "first version" are of its working
# tree before it took the mean over the engine's mask instead of the valid region, not
# committed): CPU back end, 2 threads. B = build/Tools, S = the shared data folder, R = the
# case folders (the `sim` lines at the top of ../2026-12-22-delivered/commands.sh make them),
# C = a scratch folder. The reference (ShadingSigma 0) is ../2026-12-22-hu0-floor/paper-floor100,
# small-floor100, small-real-floor100 and real-floor100.
set -euo pipefail
B=${B:-build/Tools} S=${S:-/work/shared/data} R=${R:-/tmp/acc2} C=${C:-/tmp/sh}
cases="--case $R/phantom-seed1 --case $R/phantom-seed2 --case $R/pelvic-seed3 --case $R/pancreas-seed4"
small_real="--case $R/small-pelvic-seed3 --case $R/small-pancreas-seed4"
# The first version (mean over the valid region, which moved dHU by up to 13 HU on CB07): the
# sigma on the small cases.
for s in 15 25 40; do
  $B/disc-report/disc-report --out $C/small-t$s --size small --seeds 1,2 --peers none --identity on \
    --threads 2 --shading-sigma $s
  $B/disc-report/disc-report --out $C/smallreal-t$s $small_real --peers none --identity on --threads 2 \
    --shading-sigma $s
done
# The first version with HU0 set (every case), to find the cause of the Dice loss; paper-t25 is
# the first version at 25.
for h in 60 80; do
  $B/disc-report/disc-report --out $C/paper-t25-hu$h $cases --identity on --threads 2 --peers none \
    --shading-sigma 25 --hu0 $h
done
# The recorded runs, df196f8.
$B/disc-report/disc-report --out $C/fin-paper-s25 $cases --identity on --threads 2 --peers none --shading-sigma 25
$B/disc-report/disc-report --out $C/fin-small-s25 --size small --seeds 1,2 --peers none --identity on \
  --threads 2 --shading-sigma 25
$B/disc-report/disc-report --out $C/fin-smallreal-s25 $small_real --peers none --identity on --threads 2 \
  --shading-sigma 25
$B/disc-report/disc-report --out $C/fin-real-s25 --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
  --peers none --shading-sigma 25
# Adding S in full (dHU near 0, HU0 at its floor) was a throwaway patch (an environment switch in
# df196f8's working tree, not committed): paper-f25.
# The flattening with larger patches (df196f8).
for p in 2,2,1 2,2,2; do
  $B/disc-report/disc-report --out $C/pp-${p//,/-} $cases --identity on --threads 2 --peers none --shading-sigma 25 \
    --patch-radius $p
done
$B/disc-report/disc-report --out $C/ps-2-2-1 --size small --seeds 1,2 --peers none --identity on --threads 2 \
  --shading-sigma 25 --patch-radius 2,2,1
$B/disc-report/disc-report --out $C/psr-2-2-1 $small_real --peers none --identity on --threads 2 \
  --shading-sigma 25 --patch-radius 2,2,1
# The mask on the patch means was a throwaway CPU patch (DISC_PMHU=T in CpuIntensityCorrection.cpp,
# not committed): pm-15, pm-25 are the same command as fin-paper-s25 with it.
for p in 2,2,2 2,2,1; do
  $B/disc-report/disc-report --out $C/real-pp-${p//,/-} --seeds none --real $S/pancreas-ct-cbct-001 --threads 2 \
    --peers none --shading-sigma 25 --patch-radius $p
done
# At the end of the stop (273168a), every peer:
$B/disc-report/disc-report --out $C/paper-peers-273168a $cases --identity on --threads 2
