# Foam Generator in ParaView: each kind, free and periodic.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foamtest
from foamtest import check
from paraview.simple import *

foamtest.load(globals())
for kind, boundary, cells, expected in (("Voronoi", "Free", 150, 150), ("Voronoi", "Periodic", 150, 150),
                                        ("Honeycomb", "Periodic", 48, 48), ("Double Bubble", "Free", 0, 2),
                                        ("Triple Bubble", "Free", 0, 3), ("Flower", "Free", 0, 6)):
    g = FoamGenerator(Kind=kind, Boundary=boundary)
    if cells:
        g.NumberOfCells = cells
    g.UpdatePipeline()
    n = g.GetDataInformation().GetNumberOfCells()
    check(n == expected, "%s, %s: %d bubbles (expected %d)" % (kind, boundary, n, expected))
    Delete(g)
foamtest.finish()
