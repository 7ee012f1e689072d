#!/usr/bin/env bash
# Production runs of the scaling state (not part of ctest): periodic foams coarsening by gas
# diffusion from CELLS cells down to UNTIL, SEEDS seeds for each of three starts (Poisson-Voronoi,
# Lloyd-relaxed, polydisperse), JOBS at a time; then the ensemble analysis of each start and of
# all runs together, with plots. Run times go to OUT/times.csv, one line per run.
#   CELLS=2000 UNTIL=200 SEEDS=8 JOBS=2 OUT=scaling bash scripts/scaling-runs.sh
#   STARTS=poisson CELLS=10000 UNTIL=500 EVERY=10 ... (some of the starts only)
set -euo pipefail
cd "$(dirname "$0")/.."
CELLS=${CELLS:-2000}
UNTIL=${UNTIL:-200}
SEEDS=${SEEDS:-8}
JOBS=${JOBS:-1}
EVERY=${EVERY:-5}
OUT=${OUT:-scaling}
STARTS=${STARTS:-poisson lloyd polydisperse}
[ -x build/bin/foam ] || bash scripts/setup.sh
foam=$(pwd)/build/bin/foam
mkdir -p "$OUT"
declare -A START=( [poisson]="" [lloyd]="--lloyd 10" [polydisperse]="--polydispersity 0.5" )
jobs=()
for start in $STARTS; do
  for seed in $(seq 1 "$SEEDS"); do
    jobs+=("$start $seed")
  done
done
run() {
  local start=$1 seed=$2 dir="$OUT/$1/seed$2" t0=$EPOCHREALTIME
  # shellcheck disable=SC2086
  "$foam" simulate -q --cells "$CELLS" --boundary periodic --gas diffusion --seed "$seed" \
    ${START[$start]} --until-cells "$UNTIL" --every "$EVERY" -o "$dir" ||
    echo "run $start $seed: foam simulate exit $?" >&2
  local frames; frames=$(grep -c 'part="0"' "$dir/foam.pvd" || true)
  echo "$start,$seed,$CELLS,$UNTIL,$frames,$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')" \
    >> "$OUT/times.csv"
}
echo "start,seed,cells,until,frames,seconds" > "$OUT/times.csv"
for job in "${jobs[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  # shellcheck disable=SC2086
  run $job &
done
wait
for start in $STARTS; do
  ls "$OUT/$start"/seed*/foam.pvd > "$OUT/$start/runs.txt"
  sed -i "s|^$OUT/$start/||" "$OUT/$start/runs.txt"
  "$foam" analyze --manifest "$OUT/$start/runs.txt" -o "$OUT/$start/stats" --plots "$OUT/$start/stats/plots"
done
ls "$OUT"/*/seed*/foam.pvd > "$OUT/runs.txt"
sed -i "s|^$OUT/||" "$OUT/runs.txt"
"$foam" analyze --manifest "$OUT/runs.txt" -o "$OUT/stats" --plots "$OUT/stats/plots"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); run times in $OUT/times.csv"
