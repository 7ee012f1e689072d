#!/usr/bin/env bash
# The main job: set up and build (scripts/setup.sh), generate the default foams, run the default
# coarsening of a random 1000-cell free foam to completion, analyse it and draw it, into output/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p output
build/bin/foam generate --kind voronoi --boundary free --cells 1000 --seed 1 -o output/foam-free.vtp
build/bin/foam generate --kind voronoi --boundary periodic --cells 1000 --seed 1 \
  -o output/foam-periodic.vtp
build/bin/foam relax output/foam-free.vtp -o output/foam-free-relaxed.vtp
# About a minute on one core: 1000 cells down to a double bubble in about 700 steps.
build/bin/foam simulate --cells 1000 --seed 1 --boundary free --gas imposed --every 5 \
  -o output/coarsening --name foam
build/bin/foam analyze output/coarsening/foam.pvd -o output/analysis --plots output/analysis/plots
build/bin/foam render -q output/coarsening/foam.pvd -o output/pictures --format png
build/bin/foam render output/foam-free-relaxed.vtp -o output/pictures
cat <<'MSG'

Outputs (VTK XML PolyData, one polygon per bubble):
  output/foam-free.vtp          a random free cluster of 1000 cells in the atmosphere
  output/foam-periodic.vtp      a random periodic foam of 1000 cells
  output/foam-free-relaxed.vtp  the free cluster at equilibrium (curved films, 120 degrees)
  output/coarsening/foam.pvd    the coarsening of that cluster down to a double bubble, every
                                5th step (foam_000000.vtp ...): open the .pvd in ParaView
                                (File > Open, Apply, then the play button) and colour by
                                Pressure, Sides or Area.
  output/analysis/              statistics of that run: sides.csv (p(n), m(n), Lewis), summary.csv
                                and summary.txt (mu2, Aboav-Weaire a and alpha, sum rule, fits),
                                scaling.csv (N, <A>, mu2, p(n), T1/T2 per frame), vonneumann.csv,
                                and plots/ (p(n), Aboav-Weaire, Lewis, von Neumann, <A>(t)).
  output/pictures/              foam_000000.png ... one picture per frame of the run (coloured
                                by pressure; ffmpeg -i output/pictures/foam_%06d.png foam.mp4
                                makes a video), and foam-free-relaxed.png / .svg.
MSG
