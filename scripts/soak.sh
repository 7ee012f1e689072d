#!/usr/bin/env bash
# Soak (not a test): random foams coarsened to their end, every frame re-read and validated.
# Runs seeds x sizes x {free, periodic} x {imposed, diffusion} x {monodisperse, polydisperse 0.3}
# with `foam simulate --every 10`, each under a time limit; then re-reads every frame its .pvd
# lists (`foam check SERIES.pvd`: each exact network is rebuilt and validated) and prints one
# row per run and a table of how the runs ended:
#   double bubble   a free cluster ran down to two cells
#   torus end       a periodic foam ended (three cells, only hexagons, or cells that would wrap)
#   failed step     exit 3: a step found no equilibrium; its last valid state is the last frame
#   refused         exit 2: an input or option was refused (none expected here)
#   hang            the time limit (TIMEOUT seconds) ended the run
#   crash           any other exit (a signal, an abort)
# and the frames that did not validate ("invalid frames": 0 expected).
#
# Usage: bash scripts/soak.sh [SEEDS]   (default 13: 13 x 1 size x 8 = 104 runs)
#   SIZES="300" JOBS=2 TIMEOUT=900 KEEP=0 bash scripts/soak.sh 25     (200 runs)
#   BOUNDARIES="periodic" GASES="diffusion" DISPERSITIES="0.3" select a part of the matrix,
#   FIRST_SEED=14 starts the seeds there (seeds FIRST_SEED .. SEEDS)
set -uo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
seeds=${1:-13}
first=${FIRST_SEED:-1}
sizes=${SIZES:-300}
boundaries=${BOUNDARIES:-free periodic}
gases=${GASES:-imposed diffusion}
dispersities=${DISPERSITIES:-0 0.3}
jobs=${JOBS:-2}
limit=${TIMEOUT:-900}
foam=${FOAM:-$PWD/build/bin/foam} # FOAM=path: another binary (e.g. a copy while build/ changes)
dir=$(mktemp -d)
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$dir"' EXIT

one() { # seed cells boundary gas dispersity
  local s=$1 n=$2 b=$3 g=$4 p=$5 name out rc start end why frames bad secs
  name="$n-$b-$g-$p-$s"
  out="$dir/$name"
  start=$(date +%s.%N)
  timeout "$limit" "$foam" simulate --cells "$n" --seed "$s" --boundary "$b" --gas "$g" \
    --polydispersity "$p" --every 10 --threads 1 -o "$out" > "$out.log" 2> "$out.err"
  rc=$?
  end=$(date +%s.%N)
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  case $rc in
    0) if [ "$b" = free ]; then why="double bubble"; else why="torus end"; fi
       grep -q "2 cells" "$out.log" || [ "$b" = periodic ] || why="ended early" ;;
    3) why="failed step" ;;
    2) why="refused" ;;
    124) why="hang" ;;
    *) why="crash (exit $rc)" ;;
  esac
  frames=0
  bad=0
  if [ -f "$out/foam.pvd" ]; then
    # Every frame the index lists, read and validated as every command reads it (one process).
    frames=$(grep -c '<DataSet' "$out/foam.pvd")
    bad=$("$foam" check -q "$out/foam.pvd" 2>&1 > /dev/null | grep -c . || true)
  fi
  local summary
  summary=$(grep -o '[0-9]* -> [0-9]* cells' "$out.log" | head -1)
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$n" "$b" "$g" "$p" "$s" \
    "$why" "${summary:--}" "$frames" "$bad" "$secs"
  [ "${KEEP:-0}" = 1 ] || rm -rf "$out"
}
export -f one
export dir limit foam KEEP

{
  for n in $sizes; do
    for b in $boundaries; do
      for g in $gases; do
        for p in $dispersities; do
          for s in $(seq "$first" "$seeds"); do
            echo "$s $n $b $g $p"
          done
        done
      done
    done
  done
} > "$dir/runs"

printf '| cells | boundary | gas | polydispersity | seed | end | cells start -> end | frames | invalid frames | seconds |\n'
printf '|---|---|---|---|---|---|---|---|---|---|\n'
xargs -P "$jobs" -L 1 bash -c 'one "$@"' _ < "$dir/runs" | tee "$dir/rows"

printf '\n| end | runs |\n|---|---|\n'
cut -d'|' -f7 "$dir/rows" | sed 's/^ *//; s/ *$//' | sort | uniq -c |
  awk '{ n = $1; $1 = ""; sub(/^ /, ""); printf "| %s | %d |\n", $0, n }'
awk -F'|' '{ f += $9; b += $10 } END { printf "| frames re-read | %d |\n| invalid frames | %d |\n", f, b }' "$dir/rows"
printf '| runs | %d |\n' "$(wc -l < "$dir/rows")"
