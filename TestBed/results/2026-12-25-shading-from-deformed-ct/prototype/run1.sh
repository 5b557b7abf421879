# usage: run1.sh CASE SIGMA MODE [extra disc-register args for stage 2]
set -e
c=$1; sig=$2; mode=$3; shift 3
B=${B:-build/Tools-copy}; R=/tmp/acc2/$c; O=${OUT:-/tmp/proto/out}/$c; mkdir -p $O
[ -f $O/disc/field.mha ] || $B/disc-register --ct $R/ct.mha --cbct $R/cbct.mha --out $O/disc --device cpu > $O/disc.log 2>&1
/usr/bin/python3 $(dirname $0)/smoothcorr.py $R/cbct.mha $O/disc/deformed-ct.mha $R/cbct-fov.mha $O/cbct-$mode-$sig.mha $sig $mode
tag=$mode-$sig${*:+-$(echo "$*" | tr ' ' '_')}
$B/disc-register --ct $R/ct.mha --cbct $O/cbct-$mode-$sig.mha --out $O/s2-$tag --device cpu "$@" > $O/s2-$tag.log 2>&1
$B/disc-eval --case $R --disc $O/disc --disc $O/s2-$tag --json $O/eval-$tag.json > $O/eval-$tag.md 2>&1
grep -i -m3 "field error\|mean" $O/eval-$tag.md | head -3
