#!/usr/bin/env bash
# The main job: set up and build (scripts/setup.sh), then generate the default foams into output/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p output
build/bin/foam generate --kind voronoi --boundary free --cells 1000 --seed 1 -o output/foam-free.vtp
build/bin/foam generate --kind voronoi --boundary periodic --cells 1000 --seed 1 \
  -o output/foam-periodic.vtp
build/bin/foam relax output/foam-free.vtp -o output/foam-free-relaxed.vtp
cat <<'MSG'

Outputs (VTK XML PolyData, one polygon per bubble):
  output/foam-free.vtp       a random free cluster of 1000 cells in the atmosphere
  output/foam-periodic.vtp   a random periodic foam of 1000 cells
  output/foam-free-relaxed.vtp  the free cluster at equilibrium (curved films, 120 degrees)
Open them in ParaView (File > Open), press Apply, and colour by BubbleId, Sides, Area or Pressure.
MSG
