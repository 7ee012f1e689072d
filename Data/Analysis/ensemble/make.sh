#!/usr/bin/env bash
# The small ensemble of Data/Analysis/ensemble (a regression case of the ensemble analysis and
# its scaling window): five periodic 40-cell foams coarsening by gas diffusion down to 14 cells,
# every 12th step kept. The frames only (the films files are left out to keep it small).
#   bash Data/Analysis/ensemble/make.sh    (from the repository's root, after the build)
set -euo pipefail
cd "$(dirname "$0")"
foam=../../../build/bin/foam
rm -rf run? runs.txt
for seed in 1 2 3 4 5; do
  "$foam" simulate -q --cells 40 --boundary periodic --gas diffusion --seed "$seed" \
    --until-cells 14 --every 12 -o "run$seed"
  rm -f run"$seed"/foam_films_*.vtp
  sed -i '/part="1"/d' "run$seed/foam.pvd"
  echo "run$seed/foam.pvd" >> runs.txt
done
echo "wrote $(ls run?/foam_*.vtp | wc -l) frames in $(pwd)"
