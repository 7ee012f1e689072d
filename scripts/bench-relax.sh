#!/usr/bin/env bash
# Benchmark (not a test): relax random Voronoi networks from their straight-film start, then a
# warm frame (target areas changed by 1%), with the Newton solver; prints one table row per run.
# Usage: bash scripts/bench-relax.sh [SIZES...]   (default: 100 1000 10000)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(100 1000 10000)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf '| cells | boundary | frame | iterations | seconds | T1 flips | max area error | max angle error (deg) |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for n in "${sizes[@]}"; do
  for b in free periodic; do
    build/bin/foam generate -q --cells "$n" --boundary "$b" --seed 1 -o "$dir/start.vtp"
    for frame in cold warm; do
      in="$dir/start.vtp"
      if [ "$frame" = warm ]; then
        build/bin/foam generate -q --from "$dir/relaxed.vtp" --polydispersity 0.01 -o "$dir/warm.vtp"
        in="$dir/warm.vtp"
      fi
      line=$(build/bin/foam relax "$in" -o "$dir/relaxed.vtp" 2>&1 | head -1 || true)
      it=$(sed -n 's/.*after \([0-9]*\) \(sweeps\|iterations\) in \([0-9.e-]*\) s.*/\1/p' <<<"$line")
      sec=$(sed -n 's/.*after \([0-9]*\) \(sweeps\|iterations\) in \([0-9.e-]*\) s.*/\3/p' <<<"$line")
      t1=$(sed -n 's/.*T1 flips \([0-9]*\).*/\1/p' <<<"$line")
      area=$(sed -n 's/.*area error max \([0-9.e+-]*\).*/\1/p' <<<"$line")
      angle=$(sed -n 's/.*angle error max \([0-9.e+-]*\) deg.*/\1/p' <<<"$line")
      conv=$(grep -q "^wrote.*: converged" <<<"$line" && echo "" || echo " (not converged)")
      printf '| %s | %s | %s | %s%s | %.2f | %s | %.1e | %.1e |\n' "$n" "$b" "$frame" "$it" "$conv" \
        "$sec" "$t1" "$area" "$angle"
    done
  done
done
