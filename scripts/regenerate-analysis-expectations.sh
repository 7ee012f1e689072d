#!/usr/bin/env bash
# Rewrites Data/Analysis/<case>.expected.csv from what `foam analyze` gives now, for every case of
# Data/Analysis/cases.tsv. Run it only after checking that the new numbers are right (the tests
# never regenerate anything). Tolerance: relative 1e-9 (the analysis is deterministic; the margin
# covers rounding differences between machines), at least 1e-12 absolute.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/foam ] || bash scripts/setup.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grep -v '^#' Data/Analysis/cases.tsv | while IFS=$'\t' read -r name input options; do
  [ -n "$name" ] || continue
  options=${options//@DATA@/Data}
  args=()
  [ "$input" = "-" ] || args=("Data/Analysis/$input")
  # shellcheck disable=SC2086
  build/bin/foam analyze -q "${args[@]}" -o "$tmp/$name" $options
  awk -F, 'NR == 1 { print "key,value,tolerance"; next }
    { v = $2; t = (v == "nan") ? 0 : (v < 0 ? -v : v) * 1e-9; if (t < 1e-12) t = 1e-12;
      printf "%s,%s,%.3g\n", $1, v, t }' "$tmp/$name/numbers.csv" > "Data/Analysis/$name.expected.csv"
  echo "wrote Data/Analysis/$name.expected.csv ($(($(wc -l < "Data/Analysis/$name.expected.csv") - 1)) numbers)"
done
