# Like run1.sh, but the shading estimate comes from the rigidly aligned CT (one iteration of one level).
set -e
c=$1; sig=$2; mode=$3; shift 3
B=${B:-build/Tools-copy}; R=/tmp/acc2/$c; O=${OUT:-/tmp/proto/out}/$c; mkdir -p $O
[ -f $O/rigid/deformed-ct.mha ] || $B/disc-register --ct $R/ct.mha --cbct $R/cbct.mha --out $O/rigid --device cpu --max-iterations 1 --levels 1 > $O/rigid.log 2>&1
/usr/bin/python3 $(dirname $0)/smoothcorr.py $R/cbct.mha $O/rigid/deformed-ct.mha $R/cbct-fov.mha $O/cbct0-$mode-$sig.mha $sig $mode
tag=r-$mode-$sig${*:+-$(echo "$*" | tr ' ' '_')}
$B/disc-register --ct $R/ct.mha --cbct $O/cbct0-$mode-$sig.mha --out $O/s2-$tag --device cpu "$@" > $O/s2-$tag.log 2>&1
$B/disc-eval --case $R --disc $O/disc --disc $O/s2-$tag > $O/eval-$tag.md 2>&1
echo "$c $tag: $(grep -E '^\| DISC' $O/eval-$tag.md | sed -n 2p | cut -d'|' -f3,4,8,11)"
