#!/usr/bin/env bash
# Benchmark (not a test): the equilibrium solvers on the same networks and tolerances (1e-9
# relative area, 1e-7 rad; T_dist 0.05 where films flip), one core each:
#   newton               the saddle-point Newton solver (the default), alone (--no-fallback)
#   levenberg-marquardt  the earlier Newton (the reference)
#   gauss-seidel         the paper's blocked Gauss-Seidel (no T1; stopped after GS_SECONDS)
#   evolver              Surface Evolver 2.70 (Debian evolver-nox), string model in arc mode,
#                        the network exported by `foam export`; its energy is the total film
#                        length at tension 1, ours is reported the same way (E / (2 gamma))
# Frames, for random free and periodic Voronoi networks of each size:
#   cold     the raw Voronoi network (straight films), T1 flips on
#   warm     the relaxed network with its target areas changed by 1%, T1 flips on
#   fixed    the relaxed network's topology from straight films (foam generate --straighten),
#            no T1 (the exact comparison: the same network, the same energy); Newton with its
#            start estimate (pressures and arcs from the junctions, FoamEquilibrium.h) and
#            without it (--no-start-estimate: Newton's own way from straight films)
# Sizes of 100,000 cells and more: periodic only (cold, and warm as a relaxed 10,000-cell network
# tiled to the size), Newton only, with a time limit (NEWTON_SECONDS) and --max-memory 2048.
# Then the time per coarsening step (foam simulate from the relaxed network, imposed gas, kappa
# 100, free) for STEP_SIZES.
# Every row gives the 1-minute load average when it started: this machine is shared; compare
# rows of one run only.
#
# Usage: bash scripts/bench-solvers.sh [SIZES...]   (default: 1000 10000)
#   BOUNDARIES="free periodic" (default) selects the networks of sizes below 100,000
#   GS_SECONDS=30 EVOLVER=1 NEWTON_SECONDS=900 STEP_SIZES="1000 10000" STEPS=5 bash scripts/bench-solvers.sh 1000 10000 100000
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 10000)
gsLimit=${GS_SECONDS:-30}
newtonLimit=${NEWTON_SECONDS:-900}
stepSizes=${STEP_SIZES:-1000 10000}
steps=${STEPS:-5}
useEvolver=${EVOLVER:-1}
boundaries=${BOUNDARIES:-free periodic}
if [ "$useEvolver" = 1 ] && ! command -v evolver-nox-d > /dev/null; then
  echo "bench: installing Surface Evolver (evolver-nox)" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends evolver-nox > /dev/null
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
foam=build/bin/foam
gamma=0.00025
load() { cut -d' ' -f1 /proc/loadavg; }

# Surface Evolver command files (Evolver's own language; hessian_seek is its Newton step with a
# line search on the energy: plain `hessian` diverges on free clusters, whose rotation makes the
# Hessian singular). Fixed topology (quadratic model, arcs): gradient steps, then hessian_seek
# until the energy stops changing. With T1: first in the linear model (chords; in the quadratic
# model the free midpoints of a raw network's tiny edges balloon into large arcs), gradient steps
# and t1_edgeswap of every edge shorter than T_dist until none is; then the `quadratic` command
# (arcs) and rounds of gradient steps, hessian_seek to convergence and t1_edgeswap, until a
# converged state has no short edge.
converge='for ( jj := 1 ; jj <= 60 ; jj += 1 ) { oldenergy := total_energy; hessian_seek; if abs(total_energy - oldenergy) < 1e-15 * total_energy then break }'
cat > "$dir/fixed.cmd" <<EOF
g 20
$converge
printf "ENERGY %.17g\n", total_energy
q
q
EOF
cat > "$dir/t1.cmd" <<EOF
flips := 0
rnd := 0
swapped := 1
while swapped > 0 and rnd < 20000 do { rnd := rnd + 1; g 10; reset_counts; t1_edgeswap edge where length < 0.05; swapped := t1_edgeswap_count; flips := flips + swapped; if swapped == 0 then { g 100; reset_counts; t1_edgeswap edge where length < 0.05; swapped := t1_edgeswap_count; flips := flips + swapped } }
quadratic
swapped := 1
while swapped > 0 and rnd < 20000 do { rnd := rnd + 1; g 100; $converge; reset_counts; t1_edgeswap edge where length < 0.05; swapped := t1_edgeswap_count; flips := flips + swapped }
printf "FLIPS %d\n", flips
printf "ENERGY %.17g\n", total_energy
q
q
EOF

printf '| cells | boundary | frame | solver | converged | iterations | factorizations | seconds | T1 flips | total length | max area error | max angle error (deg) | peak MB | load |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'

relax() { # cells boundary frame solver IN OUT args...
  local n=$1 b=$2 f=$3 s=$4 in=$5 out=$6
  shift 6
  local l log line conv it fac sec flips energy area angle peak
  l=$(load)
  log=$(/usr/bin/time -f "PEAK %M" "$foam" relax "$in" -o "$out" --threads 1 "$@" 2>&1 || true)
  line=$(grep "^wrote" <<<"$log" | head -1 || true)
  conv=$(grep -q ": converged" <<<"$line" && echo yes || echo no)
  [ -n "$line" ] || conv=failed # e.g. Gauss-Seidel tangled the network: nothing written
  grep -q "would need" <<<"$line" && conv="refused:$(sed -n 's/.*would need \([0-9]*\) MiB.*/\1/p' <<<"$line")MiB"
  grep -q "Levenberg-Marquardt after" <<<"$line" && conv="$conv (fallback)"
  it=$(sed -n 's/.*after \([0-9]*\) \(sweeps\|iterations\) in.*/\1/p' <<<"$line")
  fac=$(sed -n 's/.*; \([0-9]*\) factorizations.*/\1/p' <<<"$line")
  sec=$(sed -n 's/.*\(sweeps\|iterations\) in \([0-9.e+-]*\) s.*/\2/p' <<<"$line")
  flips=$(sed -n 's/.*T1 flips \([0-9]*\).*/\1/p' <<<"$line")
  energy=$(sed -n 's/.*; energy \([0-9.e+-]*\);.*/\1/p' <<<"$line")
  area=$(sed -n 's/.*area error max \([0-9.e+-]*\).*/\1/p' <<<"$line")
  angle=$(sed -n 's/.*angle error max \([0-9.e+-]*\) deg.*/\1/p' <<<"$line")
  peak=$(sed -n 's/^PEAK \([0-9]*\)/\1/p' <<<"$log")
  [ "$s" = gauss-seidel ] && fac=-
  printf '| %s | %s | %s | %s | %s | %s | %s | %.2f | %s | %s | %.1e | %.1e | %s | %s |\n' "$n" "$b" "$f" "$s" \
    "$conv" "${it:-0}" "${fac:-0}" "${sec:-0}" "${flips:-0}" \
    "$(awk -v e="${energy:-nan}" -v g="$gamma" 'BEGIN { if (e == "nan") print "-"; else printf "%.15g", e / (2 * g) }')" \
    "${area:-nan}" "${angle:-nan}" "$((${peak:-0} / 1024))" "$l"
}

evolver() { # cells boundary frame IN.vtp cmdfile model
  local n=$1 b=$2 f=$3 in=$4 cmd=$5 model=$6 l log sec energy flips peak
  "$foam" export -q "$in" -o "$dir/net.fe" --model "$model"
  l=$(load)
  /usr/bin/time -o "$dir/time.out" -f "TIME %e PEAK %M" evolver-nox-d -x -f "$cmd" "$dir/net.fe" > "$dir/evolver.out" 2>&1 || true
  log=$(cat "$dir/time.out")
  sec=$(sed -n 's/^TIME \([0-9.]*\) .*/\1/p' <<<"$log")
  peak=$(sed -n 's/.* PEAK \([0-9]*\)/\1/p' <<<"$log")
  energy=$(sed -n 's/^ENERGY \([0-9.e+-]*\)$/\1/p' "$dir/evolver.out" | tail -1)
  flips=$(sed -n 's/^FLIPS \([0-9]*\)/\1/p' "$dir/evolver.out" | tail -1)
  printf '| %s | %s | %s | evolver | %s | - | - | %.2f | %s | %s | - | - | %s | %s |\n' "$n" "$b" "$f" \
    "$([ -n "$energy" ] && echo yes || echo failed)" "${sec:-0}" "${flips:-0}" "${energy:--}" \
    "$((${peak:-0} / 1024))" "$l"
}

tileSource=""
for n in "${sizes[@]}"; do
  if [ "$n" -lt 100000 ]; then
    for b in $boundaries; do
      "$foam" generate -q --cells "$n" --boundary "$b" --seed 1 -o "$dir/cold.vtp"
      relax "$n" "$b" cold newton "$dir/cold.vtp" "$dir/relaxed.vtp" --max-iterations 400 --no-fallback
      relax "$n" "$b" cold levenberg-marquardt "$dir/cold.vtp" "$dir/lm.vtp" --solver levenberg-marquardt --max-iterations 400
      relax "$n" "$b" cold gauss-seidel "$dir/cold.vtp" "$dir/gs.vtp" --solver gauss-seidel --t-dist 0 --max-seconds "$gsLimit" --max-iterations 1000000
      [ "$useEvolver" = 1 ] && evolver "$n" "$b" cold "$dir/cold.vtp" "$dir/t1.cmd" linear
      [ -f "$dir/relaxed.vtp" ] || { echo "bench: Newton wrote no relaxed $n-cell $b network" >&2; exit 1; }
      "$foam" generate -q --from "$dir/relaxed.vtp" --polydispersity 0.01 -o "$dir/warm.vtp"
      relax "$n" "$b" warm newton "$dir/warm.vtp" "$dir/w1.vtp" --no-fallback
      relax "$n" "$b" warm "newton --flip-patch 0" "$dir/warm.vtp" "$dir/w0.vtp" --no-fallback --flip-patch 0
      relax "$n" "$b" warm levenberg-marquardt "$dir/warm.vtp" "$dir/w2.vtp" --solver levenberg-marquardt
      relax "$n" "$b" warm gauss-seidel "$dir/warm.vtp" "$dir/w3.vtp" --solver gauss-seidel --t-dist 0 --max-seconds "$gsLimit" --max-iterations 1000000
      "$foam" generate -q --from "$dir/relaxed.vtp" --straighten -o "$dir/straight.vtp"
      relax "$n" "$b" fixed newton "$dir/straight.vtp" "$dir/f1.vtp" --t-dist 0 --no-fallback
      relax "$n" "$b" fixed "newton --no-start-estimate" "$dir/straight.vtp" "$dir/f0.vtp" --t-dist 0 --no-fallback --no-start-estimate
      relax "$n" "$b" fixed levenberg-marquardt "$dir/straight.vtp" "$dir/f2.vtp" --t-dist 0 --solver levenberg-marquardt
      [ "$useEvolver" = 1 ] && evolver "$n" "$b" fixed "$dir/straight.vtp" "$dir/fixed.cmd" quadratic
      if [ "$b" = free ]; then cp "$dir/relaxed.vtp" "$dir/relaxed-free-$n.vtp"; fi
      if [ "$b" = periodic ] && [ "$n" = 10000 ]; then cp "$dir/relaxed.vtp" "$dir/tile-source.vtp"; tileSource="$dir/tile-source.vtp"; fi
    done
  else
    if [ -z "$tileSource" ]; then
      "$foam" generate -q --cells 10000 --boundary periodic --seed 1 -o "$dir/c10k.vtp"
      "$foam" relax -q "$dir/c10k.vtp" -o "$dir/tile-source.vtp" --max-iterations 400 || true
      tileSource="$dir/tile-source.vtp"
    fi
    "$foam" generate -q --cells "$n" --boundary periodic --seed 1 -o "$dir/cold.vtp"
    relax "$n" periodic cold newton "$dir/cold.vtp" "$dir/big.vtp" --max-seconds "$newtonLimit" --max-memory 2048 --max-iterations 1000 --no-fallback
    k=$(awk -v n="$n" 'BEGIN { printf "%d", sqrt(n / 10000) + 0.5 }')
    if [ $((k * k * 10000)) -eq "$n" ]; then tile="$k,$k"; else tile="$((n / 10000)),1"; fi
    "$foam" generate -q --from "$tileSource" --tile "$tile" --polydispersity 0.01 -o "$dir/warm.vtp"
    relax "$n" "periodic (tiled)" warm newton "$dir/warm.vtp" "$dir/bigw.vtp" --max-seconds "$newtonLimit" --max-memory 2048 --no-fallback
    relax "$n" "periodic (tiled)" warm levenberg-marquardt "$dir/warm.vtp" "$dir/bigw2.vtp" --solver levenberg-marquardt --max-seconds "$newtonLimit" --max-memory 2048
  fi
done

# Time per coarsening step: the first STEPS steps of the paper's Figure-6 setting (free, imposed
# gas, kappa 100, dt 1) from a relaxed network.
printf '\n| cells | flip patch | steps | seconds per step | Newton iterations per step | T1 per step | T2 per step | fallbacks | load |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for n in $stepSizes; do
  start="$dir/relaxed-free-$n.vtp"
  if [ ! -f "$start" ]; then
    "$foam" generate -q --cells "$n" --seed 1 -o "$dir/s.vtp"
    "$foam" relax -q "$dir/s.vtp" -o "$start" --max-iterations 1000 --max-memory 2048 || true
  fi
  for patch in 2 0; do # the default (FoamNewton.cxx: chunks of flips, patches around them), and one batch without
  l=$(load)
  rm -rf "$dir/run"
  "$foam" simulate -q -i "$start" --steps "$steps" --every 1 -o "$dir/run" --threads 1 --max-memory 2048 --flip-patch "$patch" || true
  python3 - "$dir/run" "$n" "$l" "$patch" <<'EOF'
import glob, re, struct, sys, zlib
# The per-step numbers are in each frame's field data (FoamRelaxSeconds, FoamRelaxIterations,
# FoamStepT1, FoamStepT2, FoamRelaxFallback), read from the .vtp's appended raw block.
def fields(path):
    data = open(path, 'rb').read()
    head, _, raw = data.partition(b'<AppendedData encoding="raw">')
    raw = raw[raw.index(b'_') + 1:]
    out = {}
    for m in re.finditer(rb'<DataArray type="(\w+)" Name="(Foam\w+)"[^>]*offset="(\d+)"', head):
        kind, name, offset = m.group(1).decode(), m.group(2).decode(), int(m.group(3))
        if kind not in ('Float64', 'Int32', 'Int64'):
            continue
        nblocks, = struct.unpack_from('<Q', raw, offset)
        if nblocks != 1:
            continue
        _, _, csize = struct.unpack_from('<QQQ', raw, offset + 8)
        block = zlib.decompress(raw[offset + 32: offset + 32 + csize])
        fmt = {'Float64': 'd', 'Int32': 'i', 'Int64': 'q'}[kind]
        if len(block) == struct.calcsize('<' + fmt):
            out[name] = struct.unpack('<' + fmt, block)[0]
    return out
frames = sorted(glob.glob(sys.argv[1] + '/foam_[0-9]*.vtp'))[1:]
rows = [fields(f) for f in frames]
if not rows:
    print('| %s | %s | 0 | - | - | - | - | - | %s |' % (sys.argv[2], sys.argv[4], sys.argv[3])); sys.exit()
mean = lambda k: sum(r.get(k, 0) for r in rows) / len(rows)
print('| %s | %s | %d | %.2f | %.1f | %.0f | %.0f | %d | %s |' % (sys.argv[2], sys.argv[4], len(rows), mean('FoamRelaxSeconds'),
      mean('FoamRelaxIterations'), mean('FoamStepT1'), mean('FoamStepT2'),
      sum(1 for r in rows if r.get('FoamRelaxFallback', 0) > 0), sys.argv[3]))
EOF
  done
done
