#!/usr/bin/env bash
# Regenerates the Surface Evolver reference of Data/Evolver (not run by the tests, which read its
# output): for a free and a periodic 60-cell random network, our relaxed topology from straight
# films (straight-*.vtp, `foam generate --straighten`), exported with `foam export` (string model,
# arc mode) and relaxed by Surface Evolver 2.70 (Debian evolver-nox): gradient steps, then
# hessian_seek until the energy stops changing, then three plain Newton steps (`hessian`: the
# energy stops changing while the junctions of a free cluster, whose rigid motions leave the
# Hessian singular, are still 1e-8 off; far from the minimum plain `hessian` diverges, near it
# it converges). Evolver's final state is *.evolver.txt:
#   ENERGY e           total film length (tension 1)
#   BODY i p area      body i (the i-th real cell in face order): pressure (outside 0), area
#   VERTEX i x y       vertex i (junction i-1)
#   EDGE i length      edge i (film i-1): its arc length
# Usage: bash Data/Evolver/make_reference.sh [path/to/foam]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
foam=${1:-$here/../../build/bin/foam}
command -v evolver-nox-d > /dev/null || { echo "needs Surface Evolver: apt-get install evolver-nox" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
converge='for ( jj := 1 ; jj <= 60 ; jj += 1 ) { oldenergy := total_energy; hessian_seek; if abs(total_energy - oldenergy) < 1e-15 * total_energy then break }'
cat > "$tmp/relax.cmd" <<CMD
g 20
$converge
$converge
hessian
hessian
hessian
printf "ENERGY %.17g\n", total_energy
foreach body bb do printf "BODY %d %.17g %.17g\n", bb.id, bb.pressure, bb.volume
foreach vertex vv where not mid_edge do printf "VERTEX %d %.17g %.17g\n", vv.id, vv.x, vv.y
foreach edge ee do printf "EDGE %d %.17g\n", ee.id, ee.length
q
q
CMD
for b in free periodic; do
  "$foam" generate -q --cells 60 --boundary "$b" --seed 7 -o "$tmp/raw.vtp"
  "$foam" relax -q "$tmp/raw.vtp" -o "$tmp/relaxed.vtp" --threads 1
  "$foam" generate -q --from "$tmp/relaxed.vtp" --straighten -o "$here/straight-$b.vtp"
  "$foam" export -q "$here/straight-$b.vtp" -o "$tmp/$b.fe"
  evolver-nox-d -x -f "$tmp/relax.cmd" "$tmp/$b.fe" > "$tmp/$b.out" 2>&1
  grep -E '^(ENERGY|BODY|VERTEX|EDGE) ' "$tmp/$b.out" > "$here/$b.evolver.txt"
  echo "$b: $(grep ^ENERGY "$here/$b.evolver.txt")"
done
