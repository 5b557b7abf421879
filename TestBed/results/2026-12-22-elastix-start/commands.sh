# Sixth session, 2026-12-22: the elastix peer's start and its bending-energy penalty.
# Cases in /tmp/acc2 (simulated with the lines at the top of ../2026-12-22-delivered/commands.sh).
R=build/Tools/disc-report/disc-report; C=/tmp/acc2
PAPER="--case $C/phantom-seed1 --case $C/phantom-seed2 --case $C/pelvic-seed3 --case $C/pancreas-seed4"
# Starts: copies of TestBed/peers with elastix-rigid.txt's AutomaticTransformInitialization "true"
# and AutomaticTransformInitializationMethod GeometricalCenter or CenterOfGravity in P.
$R --out paper-real-ct-elastix-centres --case $C/pelvic-seed3 --case $C/pancreas-seed4 --peers elastix --peer-params P --threads 2
$R --out paper-phantoms-elastix-centres --case $C/phantom-seed1 --case $C/phantom-seed2 --peers elastix --peer-params P --threads 2
# Every peer at a2d8b5d (the centre start, no penalty):
$R --out paper-peers-a2d8b5d $PAPER --identity on --threads 2
# The penalty: P holds elastix-bspline.txt with MultiMetricMultiResolutionRegistration, Metric
# "AdvancedMattesMutualInformation" "TransformBendingEnergyPenalty", Metric0Weight 1, Metric1Weight W.
for W in 0.1 10 100 1000 10000; do
  $R --out paper-elastix-bending-$W $PAPER --peers elastix --peer-params P-$W --threads 2
done
$R --out paper-peers-8ef9cc7 $PAPER --identity on --threads 2   # every peer, final setting
