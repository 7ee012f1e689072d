#!/usr/bin/env bash
# Benchmark (not a test): the paper's blocked Gauss-Seidel against the global Newton solver (with
# its closed-form Jacobian, and with central differences) on the same networks and tolerances
# (1e-9 relative area, 1e-7 rad): random free and periodic Voronoi networks, (a) cold from the
# straight-film start, (b) warm: the relaxed network with its target areas changed by 1%.
# Prints one markdown table; the last column is Gauss-Seidel's time over the row's time.
# Usage: bash scripts/bench-solvers.sh [GS_SECONDS] [SIZES...]   (defaults: 60 100 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
limit=${1:-60}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(100 1000)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() { # solver args... -> "converged iterations seconds area angle peakMB"
  local out
  out=$(/usr/bin/time -f "PEAK %M" build/bin/foam relax "$@" 2>&1 || true)
  local line; line=$(grep "^wrote" <<<"$out" | head -1)
  local conv; conv=$(grep -q ": converged" <<<"$line" && echo yes || echo no)
  [ -n "$line" ] || conv=failed # e.g. Gauss-Seidel tangled the network: nothing written
  local it; it=$(sed -n 's/.*after \([0-9]*\) sweeps.*/\1/p' <<<"$line")
  local sec; sec=$(sed -n 's/.*sweeps in \([0-9.e+-]*\) s.*/\1/p' <<<"$line")
  local area; area=$(sed -n 's/.*area error max \([0-9.e+-]*\).*/\1/p' <<<"$line")
  local angle; angle=$(sed -n 's/.*angle error max \([0-9.e+-]*\) deg.*/\1/p' <<<"$line")
  local peak; peak=$(sed -n 's/^PEAK \([0-9]*\)/\1/p' <<<"$out")
  echo "$conv ${it:-0} ${sec:-0} ${area:-nan} ${angle:-nan} $((${peak:-0} / 1024))"
}
printf '| cells | boundary | frame | solver | converged | iterations | seconds | max area error | max angle error (deg) | peak MB | GS time / this |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|\n'
for n in "${sizes[@]}"; do
  for b in free periodic; do
    build/bin/foam generate -q --cells "$n" --boundary "$b" --seed 1 -o "$dir/cold.vtp"
    build/bin/foam relax -q "$dir/cold.vtp" -o "$dir/relaxed.vtp" --max-iterations 400 || true
    build/bin/foam generate -q --from "$dir/relaxed.vtp" --polydispersity 0.01 -o "$dir/warm.vtp"
    for frame in cold warm; do
      read -r gc gi gs ga gg gp <<<"$(run "$dir/$frame.vtp" -o "$dir/out.vtp" --solver gauss-seidel \
        --max-seconds "$limit" --max-iterations 1000000)"
      rows=("gauss-seidel $gc $gi $gs $ga $gg $gp")
      for j in closed-form differences; do
        rows+=("newton-$j $(run "$dir/$frame.vtp" -o "$dir/out.vtp" --jacobian "$j" --max-iterations 400)")
      done
      for row in "${rows[@]}"; do
        read -r solver c i s a g p <<<"$row"
        ratio=$(awk -v gs="$gs" -v s="$s" -v gc="$gc" 'BEGIN { if (s <= 0 || gc == "failed") print "-";
          else printf "%s%.0f", (gc == "yes" ? "" : ">"), gs / s }')
        [ "$solver" = gauss-seidel ] && ratio=1
        printf '| %s | %s | %s | %s | %s | %s | %.2f | %.1e | %.1e | %s | %s |\n' "$n" "$b" "$frame" \
          "$solver" "$c" "$i" "$s" "$a" "$g" "$p" "$ratio"
      done
    done
  done
done
