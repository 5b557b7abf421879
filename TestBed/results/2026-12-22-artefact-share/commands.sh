# Sixth session, 2026-12-22: where the error comes from (the artefact-free run, the artefacts one
# by one) and the tries judged with it. Cases in /tmp/acc2 (simulated with the lines at the top of
# ../2026-12-22-delivered/commands.sh); R = build/Tools/disc-report/disc-report.
B=build/Tools; R=$B/disc-report/disc-report; C=/tmp/acc2
PAPER="--case $C/phantom-seed1 --case $C/phantom-seed2 --case $C/pelvic-seed3 --case $C/pancreas-seed4"
sim() { n=$1; shift; $B/disc-simulate/disc-simulate --out $C/$n --seed 1 "$@" --no-dicom --threads 2 --quiet; }

# The defaults with the CT also registered to each case's artefact-free primary (23a841f).
$R --out paper-artefact-free-23a841f $PAPER --peers none --artefact-free on --threads 2

# Phantom seed 1 with one artefact at a time.
sim art-noscatter-seed1 --spr 0
sim art-nonoise-seed1 --photons 100000000
sim art-neither-seed1 --spr 0 --photons 100000000
sim art-analytic-seed1 --model analytic
$R --out phantom-seed1-artefacts-one-by-one --case $C/art-noscatter-seed1 --case $C/art-nonoise-seed1 \
   --case $C/art-neither-seed1 --case $C/art-analytic-seed1 --peers none --artefact-free on --threads 2

# Throwaway patches (not in the tree), each run with identity on:
#  paper-tissue-weighted: the field's Gaussian as a normalised convolution, weight 1 where the
#    CBCT is above -500 HU inside the force region and 0.01 elsewhere (DISC_NC=-500 DISC_NC_EPS=0.01);
#  paper-tissue-weighted-outside-valid-1: the same with weight 1 outside the force region too;
#  paper-cbct-blur-1mm: the CBCT blurred by a 1 mm Gaussian before the deformable stage (DISC_CBCT_BLUR=1).
$R --out paper-tissue-weighted $PAPER --peers none --identity on --threads 2
# Correction patches beyond PatchRadius's range (its bound raised to 30 for the run):
for r in 5,5,2 10,10,4 20,20,8; do
  $R --out seed1-patch-${r//,/-} --case $C/phantom-seed1 --peers none --threads 2 --patch-radius $r
done
# The active force (the CT's gradient only):
$R --out paper-force-active $PAPER --peers none --identity on --threads 2 --force active
$R --out paper-force-active-stop-relative-0.1 $PAPER --peers none --identity on --threads 2 --force active --stop-relative 0.1
# Noise-aware a (throwaway: DISC_NOISE_VAR subtracted from the patch variance of S in PatchCoefficients):
DISC_NOISE_VAR=430 $R --out seed1-noise-aware-a --case $C/phantom-seed1 --peers none --identity on --threads 2
DISC_NOISE_VAR=790 $R --out pelvic-noise-aware-a --case $C/pelvic-seed3 --peers none --identity on --threads 2
