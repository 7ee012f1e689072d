# Foam Coarsening in a real ParaView process: the plugin loads, the time slider runs the
# coarsening, frames repeat when the time goes back, the films come out on their own port.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foamtest
from foamtest import check, field, near
from paraview.simple import *

foamtest.load(globals())
source = FoamCoarsening(NumberOfCells=200, Seed=3, NumberOfSteps=12)
times = list(source.TimestepValues)
check(times == [float(k) for k in range(13)], "13 time steps 0..12 for the time slider: %s" % times)

# Through the proxies, as the time slider does it.
source.UpdatePipeline(0.0)
start = source.GetDataInformation(0).GetNumberOfCells()
source.UpdatePipeline(12.0)
later = source.GetDataInformation(0).GetNumberOfCells()
check(start == 200, "200 bubbles at time 0 (got %d)" % start)
check(later < start, "fewer bubbles at time 12 (%d < %d)" % (later, start))
films = source.GetDataInformation(1)
check(films.GetNumberOfCells() > 0, "films as polylines on the second port (%d)" % films.GetNumberOfCells())

# The algorithm itself: frame 6 reached going back equals frame 6 of a fresh source.
algorithm = source.GetClientSideObject()
algorithm.UpdateTimeStep(6.0)
frame = algorithm.GetOutputDataObject(0)
check(field(frame, "FoamStep") == 6, "the frame of time 6 is step 6 (%s)" % field(frame, "FoamStep"))
area = frame.GetCellData().GetArray("Area")
back = [area.GetValue(i) for i in range(area.GetNumberOfTuples())]
fresh = FoamCoarsening(NumberOfCells=200, Seed=3, NumberOfSteps=12).GetClientSideObject()
fresh.UpdateTimeStep(6.0)
area = fresh.GetOutputDataObject(0).GetCellData().GetArray("Area")
straight = [area.GetValue(i) for i in range(area.GetNumberOfTuples())]
check(back == straight, "going back in time gives the frame of a straight run, bit for bit (%d cells)" % len(back))
scalars = frame.GetCellData().GetScalars()
check(scalars is not None and scalars.GetName() == "ExcessPressure", "ExcessPressure is the active scalars")
ids = frame.GetCellData().GetGlobalIds()
check(ids is not None and ids.GetName() == "BubbleId", "BubbleId is the global ids")
lines = algorithm.GetOutputDataObject(1)
for name in ("Curvature", "Length"):
    check(lines.GetCellData().GetArray(name) is not None, "films carry %s" % name)
foamtest.finish()
