# The statistics filters in ParaView give foam analyze's numbers on the same network and series.
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foamtest
from foamtest import check, near
from paraview.simple import *

foamtest.load(globals())
if not foamtest.FOAM:
    print("no foam executable given: nothing to compare with")
    sys.exit(1)
work = foamtest.temporary()
network = os.path.join(work, "relaxed.vtp")
subprocess.run([foamtest.FOAM, "generate", "-q", "--cells", "300", "--seed", "2", "--relax", "-o", network], check=True)
subprocess.run([foamtest.FOAM, "analyze", network, "-o", os.path.join(work, "one")], check=True, stdout=subprocess.DEVNULL)
with open(os.path.join(work, "one", "summary.csv")) as f:
    expected = {r["quantity"]: float(r["value"]) for r in csv.DictReader(f)}

reader = XMLPolyDataReader(FileName=[network])
stats = FoamNetworkStatistics(Input=reader)
stats.UpdatePipeline()
got = foamtest.summary(stats.GetClientSideObject().GetOutputDataObject(1))
for q in ("cells_used", "mean_sides", "mu2", "aboav_a", "lewis_slope"):
    near(got[q], expected[q], 1e-12, "Foam Network Statistics %s equals foam analyze's" % q)

# A coarsening series: Foam Coarsening Statistics over the time steps of Foam Coarsening against
# foam analyze of foam simulate's series of the same run.
series = os.path.join(work, "run")
subprocess.run([foamtest.FOAM, "simulate", "-q", "--cells", "200", "--seed", "3", "--steps", "8", "-o", series], check=True)
subprocess.run([foamtest.FOAM, "analyze", os.path.join(series, "foam.pvd"), "-o", os.path.join(work, "series")],
               check=True, stdout=subprocess.DEVNULL)
source = FoamCoarsening(NumberOfCells=200, Seed=3, NumberOfSteps=8)
coarsening = FoamCoarseningStatistics(Input=source)
coarsening.UpdatePipeline()
scaling = coarsening.GetClientSideObject().GetOutputDataObject(0)
cells = foamtest.column(scaling, "cells")
check(cells is not None and len(cells) == 9, "one row per time step (%s)" % cells)
with open(os.path.join(work, "series", "scaling.csv")) as f:
    rows = list(csv.DictReader(f))
check(len(rows) == 9, "foam analyze: 9 frames (%d)" % len(rows))
for k, r in enumerate(rows[: len(cells or [])]):
    check(int(float(r["cells"])) == int(cells[k]), "step %d: %s cells in both" % (k, r["cells"]))
mu2 = foamtest.column(scaling, "mu2")
for k, r in enumerate(rows[: len(mu2 or [])]):
    near(float(mu2[k]), float(r["mu2"]), 1e-12, "step %d: mu2 equals foam analyze's" % k)

# Foam Relax on the plain polygons of a straight-film network equals foam relax on that file.
straight = os.path.join(work, "straight.vtp")
relaxed = os.path.join(work, "straight-relaxed.vtp")
subprocess.run([foamtest.FOAM, "generate", "-q", "--cells", "150", "--seed", "4", "-o", straight], check=True)
subprocess.run([foamtest.FOAM, "relax", "-q", straight, "-o", relaxed], check=True)
relax = FoamRelax(Input=XMLPolyDataReader(FileName=[straight]))
relax.UpdatePipeline()
ours = relax.GetClientSideObject().GetOutputDataObject(0)
check(foamtest.field(ours, "FoamRelaxConverged") == 1, "Foam Relax converged")
theirs = XMLPolyDataReader(FileName=[relaxed])
theirs.UpdatePipeline()
reference = theirs.GetClientSideObject().GetOutputDataObject(0)
near(foamtest.field(ours, "FoamRelaxEnergy"), foamtest.field(reference, "FoamRelaxEnergy"), 1e-12,
     "Foam Relax's energy equals foam relax's")
check(ours.GetNumberOfCells() == reference.GetNumberOfCells() == 150, "150 bubbles in both")
foamtest.finish()
