#!/usr/bin/env bash
# Benchmark (not a test): the paper's blocked Gauss-Seidel, its coloured (red-black) parallel
# variant and the global Newton solver on the same networks and tolerances (1e-9 relative area,
# 1e-7 rad): random free and periodic Voronoi networks, (a) cold from the straight-film start,
# (b) warm: the relaxed network with its target areas changed by 1% (as after a coarsening step).
# Prints one markdown table; the last column is the paper's Gauss-Seidel time over the row's time
# (">" when Gauss-Seidel did not converge within its time limit, so the true ratio is larger).
#
# Sizes below 100,000 cells: free and periodic, every solver. Sizes of 100,000 cells and more:
# periodic only; the warm frame is a relaxed 10,000-cell periodic network tiled (foam generate
# --tile) to the size and changed by 1% (relaxing such a network from scratch takes hours), and
# Newton has NEWTON_SECONDS and a 2 GiB factorization limit (the issue's memory budget).
#
# Usage: bash scripts/bench-solvers.sh [GS_SECONDS] [SIZES...]   (defaults: 30 1000 10000)
#        NEWTON_SECONDS=300 bash scripts/bench-solvers.sh 60 100000 1000000
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
limit=${1:-30}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 10000)
newtonLimit=${NEWTON_SECONDS:-600}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
foam=build/bin/foam

run() { # IN OUT args... -> "converged iterations seconds area angle peakMB"
  local in=$1 out=$2
  shift 2
  local log
  log=$(/usr/bin/time -f "PEAK %M" "$foam" relax "$in" -o "$out" "$@" 2>&1 || true)
  local line; line=$(grep "^wrote" <<<"$log" | head -1)
  local conv; conv=$(grep -q ": converged" <<<"$line" && echo yes || echo no)
  [ -n "$line" ] || conv=failed # e.g. Gauss-Seidel tangled the network: nothing written
  grep -q "would need" <<<"$line" && conv="refused:$(sed -n 's/.*would need \([0-9]*\) MiB.*/\1/p' <<<"$line")MiB"
  local it; it=$(sed -n 's/.*after \([0-9]*\) sweeps.*/\1/p' <<<"$line")
  local sec; sec=$(sed -n 's/.*sweeps in \([0-9.e+-]*\) s.*/\1/p' <<<"$line")
  local area; area=$(sed -n 's/.*area error max \([0-9.e+-]*\).*/\1/p' <<<"$line")
  local angle; angle=$(sed -n 's/.*angle error max \([0-9.e+-]*\) deg.*/\1/p' <<<"$line")
  local peak; peak=$(sed -n 's/^PEAK \([0-9]*\)/\1/p' <<<"$log")
  echo "$conv ${it:-0} ${sec:-0} ${area:-nan} ${angle:-nan} $((${peak:-0} / 1024))"
}

printf '| cells | boundary | frame | solver | threads | converged | iterations | seconds | max area error | max angle error (deg) | peak MB | GS time / this |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|\n'
row() { # cells boundary frame solver threads "result" gsResult
  local n=$1 b=$2 f=$3 s=$4 t=$5 c i sec a g p gc gi gs ga gg gp ratio
  read -r c i sec a g p <<<"$6"
  read -r gc gi gs ga gg gp <<<"$7"
  ratio=$(awk -v gs="$gs" -v s="$sec" -v gc="$gc" -v c="$c" 'BEGIN {
    if (s <= 0 || gc == "failed" || c != "yes") print "-";
    else printf "%s%.0f", (gc == "yes" ? "" : ">"), gs / s }')
  [ "$s" = gauss-seidel ] && [ "$c" != failed ] && ratio=1
  printf '| %s | %s | %s | %s | %s | %s | %s | %.2f | %.1e | %.1e | %s | %s |\n' "$n" "$b" "$f" "$s" "$t" \
    "$c" "$i" "$sec" "$a" "$g" "$p" "$ratio"
}
bench() { # cells boundary frame file [newton args...]
  local n=$1 b=$2 f=$3 in=$4
  shift 4
  local gs col n1 n2
  rm -f "$dir/n2.vtp" # the warm frames below are made from this run's result only
  gs=$(run "$in" "$dir/gs.vtp" --solver gauss-seidel --max-seconds "$limit" --max-iterations 1000000 --threads 1)
  col=$(run "$in" "$dir/gsc.vtp" --solver gauss-seidel-coloured --max-seconds "$limit" --max-iterations 1000000 --threads 2)
  [ "$n" -ge 100000 ] || n1=$(run "$in" "$dir/n1.vtp" --threads 1 --max-iterations 400 "$@")
  n2=$(run "$in" "$dir/n2.vtp" --threads 2 --max-iterations 400 "$@")
  row "$n" "$b" "$f" gauss-seidel 1 "$gs" "$gs"
  row "$n" "$b" "$f" gauss-seidel-coloured 2 "$col" "$gs"
  [ "$n" -ge 100000 ] || row "$n" "$b" "$f" newton 1 "$n1" "$gs" # (large sizes: 2 threads only)
  row "$n" "$b" "$f" newton 2 "$n2" "$gs"
}

tileSource="" # a relaxed 10,000-cell periodic network, for the large warm frames
for n in "${sizes[@]}"; do
  if [ "$n" -lt 100000 ]; then
    for b in free periodic; do
      "$foam" generate -q --cells "$n" --boundary "$b" --seed 1 -o "$dir/cold.vtp"
      bench "$n" "$b" cold "$dir/cold.vtp"
      # The warm frame: Newton's cold result (2 threads) with its targets changed by 1%.
      [ -f "$dir/n2.vtp" ] || { echo "bench: Newton wrote no relaxed $n-cell $b network" >&2; exit 1; }
      "$foam" generate -q --from "$dir/n2.vtp" --polydispersity 0.01 -o "$dir/warm.vtp"
      bench "$n" "$b" warm "$dir/warm.vtp"
      if [ "$b" = periodic ] && [ "$n" = 10000 ]; then
        cp "$dir/n2.vtp" "$dir/tile-source.vtp"
        tileSource="$dir/tile-source.vtp"
      fi
    done
  else
    if [ -z "$tileSource" ]; then
      "$foam" generate -q --cells 10000 --boundary periodic --seed 1 -o "$dir/c10k.vtp"
      "$foam" relax -q "$dir/c10k.vtp" -o "$dir/tile-source.vtp" --max-iterations 400 || true
      tileSource="$dir/tile-source.vtp"
    fi
    if [ $((n % 10000)) -ne 0 ]; then
      echo "bench: sizes of 100,000 cells and more must be multiples of 10,000 (tiles)" >&2
      exit 2
    fi
    k=$(awk -v n="$n" 'BEGIN { printf "%d", sqrt(n / 10000) + 0.5 }')
    "$foam" generate -q --cells "$n" --boundary periodic --seed 1 -o "$dir/cold.vtp"
    bench "$n" periodic cold "$dir/cold.vtp" --max-seconds "$newtonLimit" --max-memory 2048
    if [ $((k * k * 10000)) -eq "$n" ]; then
      "$foam" generate -q --from "$tileSource" --tile "$k,$k" --polydispersity 0.01 -o "$dir/warm.vtp"
    else
      "$foam" generate -q --from "$tileSource" --tile "$((n / 10000)),1" --polydispersity 0.01 -o "$dir/warm.vtp"
    fi
    bench "$n" "periodic (tiled)" warm "$dir/warm.vtp" --max-seconds "$newtonLimit" --max-memory 2048
  fi
done
