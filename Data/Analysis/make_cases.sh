#!/usr/bin/env bash
# Makes the reference networks of Data/Analysis (run from the repository root after a build;
# needs Python's VTK, Debian python3-vtk9, for the plain patch). Not part of the tests: the files
# are committed. After changing them, regenerate the expectations:
#   bash scripts/regenerate-analysis-expectations.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
foam=build/bin/foam
out=Data/Analysis
$foam generate -q --kind honeycomb --boundary periodic --cells 64 -o $out/honeycomb.vtp
$foam generate -q --cells 300 --boundary periodic --seed 6 --relax -o $out/relaxed.vtp
# A Poisson-Voronoi patch as another program would write it: plain polygons, no Foam arrays.
$foam generate -q --cells 300 --seed 5 -o $out/voronoi-full.vtp
/usr/bin/python3 - "$out/voronoi-full.vtp" "$out/voronoi-patch.vtp" <<'PY'
import sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.vtkCommonDataModel import vtkPolyData
r = vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
pd = vtkPolyData(); pd.SetPoints(r.GetOutput().GetPoints()); pd.SetPolys(r.GetOutput().GetPolys())
w = vtkXMLPolyDataWriter(); w.SetFileName(sys.argv[2]); w.SetInputData(pd); w.SetDataModeToAscii(); w.Write()
PY
rm -f $out/voronoi-full.vtp
rm -rf $out/series
$foam simulate -q --cells 100 --seed 3 --gas diffusion --kappa 60 --steps 12 --every 2 \
  -o $out/series --name series
