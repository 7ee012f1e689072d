# Frames as ParaView reads them: a series opens as bubbles and films, and Integrate Variables and
# Cell Size give the bubbles' areas (to the sampling tolerance), with no filter in between.
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foamtest
from foamtest import check, near
from paraview import servermanager
from paraview.simple import *
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet

if not foamtest.FOAM:
    print("no foam executable given: nothing to read")
    sys.exit(1)
work = foamtest.temporary()
series = os.path.join(work, "run")
subprocess.run([foamtest.FOAM, "simulate", "-q", "--cells", "300", "--seed", "4", "--steps", "6", "-o", series],
               check=True)
reader = OpenDataFile(os.path.join(series, "foam.pvd"))
times = list(reader.TimestepValues)
check(len(times) == 7, "7 time steps (%d)" % len(times))
last = times[-1]
reader.UpdatePipeline(last)
data = servermanager.Fetch(reader)
names = [data.GetMetaData(i).Get(vtkCompositeDataSet.NAME()) for i in range(data.GetNumberOfBlocks())]
check(names == ["Bubbles", "Films"], "the series opens as the blocks Bubbles and Films (%s)" % names)


def leaf(block):
    while block.IsA("vtkMultiBlockDataSet"):
        block = block.GetBlock(0)
    return block


bubbles, films = leaf(data.GetBlock(0)), leaf(data.GetBlock(1))
n = bubbles.GetNumberOfCells()
check(n > 100 and bubbles.GetNumberOfStrips() == n, "one triangle strip per bubble (%d)" % n)
check(films.GetNumberOfLines() == films.GetNumberOfCells() > n,
      "films as polylines (%d)" % films.GetNumberOfLines())
for name in ("Curvature", "Length", "BubbleIds"):
    check(films.GetCellData().GetArray(name) is not None, "films carry %s" % name)
area = bubbles.GetCellData().GetArray("Area")
perimeter = bubbles.GetCellData().GetArray("Perimeter")
exact = sum(area.GetValue(c) for c in range(n))
# Samples stray at most 1e-4 from their arcs: a cell's outline is within (2/3) 1e-4 of its
# perimeter of its exact area.
bound = sum(2.0 / 3.0 * 1e-4 * perimeter.GetValue(c) for c in range(n))

integrated = IntegrateVariables(Input=reader)
integrated.UpdatePipeline(last)
total = servermanager.Fetch(integrated).GetCellData().GetArray("Area").GetValue(0)
check(abs(total - exact) <= bound,
      "Integrate Variables gives the bubbles' total area: %.12g against %.12g (bound %.3g)" % (total, exact, bound))

sizes = CellSize(Input=reader)
sizes.UpdatePipeline(last)
sized = leaf(servermanager.Fetch(sizes).GetBlock(0))
measured = sized.GetCellData().GetArray("Area")
worst = max(abs(measured.GetValue(c) - area.GetValue(c)) - 2.0 / 3.0 * 1e-4 * perimeter.GetValue(c)
            for c in range(n))
check(worst <= 0.0, "Cell Size gives every bubble its area within the sampling bound (worst excess %.3g)" % worst)

# The same outlines as polygons (the frames of before) integrate wrongly: what the test guards.
polygons = foamtest.polygons_of_strips(bubbles)
fan = IntegrateVariables(Input=PVTrivialProducer())
fan.Input.GetClientSideObject().SetOutput(polygons)
fan.UpdatePipeline()
wrong = servermanager.Fetch(fan).GetCellData().GetArray("Area").GetValue(0)
check(wrong - exact > 10 * bound,
      "as polygons (fans from their first points) the same bubbles would integrate to %.12g" % wrong)
foamtest.finish()
