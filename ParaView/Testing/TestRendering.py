# What ParaView draws (run under xvfb-run): a relaxed double bubble of unequal cells, coloured by
# ExcessPressure as it opens; the pixel inside the bulge of the middle film has the colour of the
# small bubble the film bulges out of, not that of its neighbour.
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import foamtest
from foamtest import check
from paraview import servermanager
from paraview.simple import *
from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkIOImage import vtkPNGReader

if not foamtest.FOAM:
    print("no foam executable given: nothing to draw")
    sys.exit(1)
work = foamtest.temporary()
start, network = os.path.join(work, "double.vtp"), os.path.join(work, "relaxed.vtp")
subprocess.run([foamtest.FOAM, "generate", "-q", "--kind", "double", "--ratio", "3", "-o", start], check=True)
subprocess.run([foamtest.FOAM, "relax", "-q", start, "-o", network], check=True)

reader = OpenDataFile(network)
reader.UpdatePipeline()
frame = servermanager.Fetch(reader)
fd = frame.GetFieldData()
excess = frame.GetCellData().GetArray("ExcessPressure")
small = 0 if excess.GetValue(0) > excess.GetValue(1) else 1
# The middle film: the only one between the two bubbles (FoamFilmCells: the ghost is cell 2).
cells, junctions = fd.GetArray("FoamFilmCells"), fd.GetArray("FoamFilmJunctions")
position = fd.GetArray("FoamJunctionPosition")
middle = [e for e in range(cells.GetNumberOfTuples()) if max(cells.GetTuple2(e)) < 2]
check(len(middle) == 1, "one film between the two bubbles")
a, b = (position.GetTuple2(int(j)) for j in junctions.GetTuple2(middle[0]))
chord = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
# The film's midpoint: the frame's sample nearest the chord's bisector among those shared by both
# bubbles' outlines (the points of the strips of both cells, not junctions).
outline = [set(), set()]
ids = vtkIdList()
for c in range(2):
    frame.GetCellPoints(c, ids)
    outline[c] = {ids.GetId(k) for k in range(ids.GetNumberOfIds())}
junction = frame.GetPointData().GetArray("Junction")
shared = [p for p in outline[0] & outline[1] if junction.GetValue(p) == 0]
check(len(shared) > 4, "the middle film is curved and sampled (%d samples)" % len(shared))
dx, dy = b[0] - a[0], b[1] - a[1]
mid = min(shared, key=lambda p: abs((frame.GetPoint(p)[0] - chord[0]) * dx + (frame.GetPoint(p)[1] - chord[1]) * dy))
m = frame.GetPoint(mid)
inBulge = ((chord[0] + m[0]) / 2, (chord[1] + m[1]) / 2)  # halfway between chord and arc


def inside(poly, x, y):
    hit = False
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            hit = not hit
    return hit


polygons = foamtest.polygons_of_strips(frame)
loops = []
for c in range(2):
    polygons.GetCellPoints(c, ids)
    loops.append([frame.GetPoint(ids.GetId(k))[:2] for k in range(ids.GetNumberOfIds())])
owner = [c for c in range(2) if inside(loops[c], *inBulge)]
check(owner == [small], "the bulge belongs to the small bubble, which has the higher pressure")
# A point deep in each bubble: halfway from the chord to the bubble's farthest outline point.
deep = []
for c in range(2):
    far = max(loops[c], key=lambda p: (p[0] - chord[0]) ** 2 + (p[1] - chord[1]) ** 2)
    deep.append(((far[0] + chord[0]) / 2, (far[1] + chord[1]) / 2))
    check(inside(loops[c], *deep[c]), "a probe point inside bubble %d" % c)


def draw(source, png):
    view = CreateView("RenderView")
    view.ViewSize = [400, 300]
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    display = Show(source, view)
    ColorBy(display, ("CELLS", "ExcessPressure"))
    display.RescaleTransferFunctionToDataRange(False, True)
    view.CameraParallelProjection = 1
    view.ResetCamera(False)
    Render(view)
    renderer = view.GetRenderer()
    pixels = {}
    for name, (x, y) in (("bulge", inBulge), ("small", deep[small]), ("large", deep[1 - small])):
        renderer.SetWorldPoint(x, y, 0.0, 1.0)
        renderer.WorldToDisplay()
        pixels[name] = renderer.GetDisplayPoint()[:2]
    SaveScreenshot(png, view, ImageResolution=[400, 300])
    image = vtkPNGReader()
    image.SetFileName(png)
    image.Update()
    out = image.GetOutput()

    def colour(px):
        return [out.GetScalarComponentAsDouble(int(round(px[0])), int(round(px[1])), 0, k) for k in range(3)]

    Delete(view)
    return {name: colour(px) for name, px in pixels.items()}


def distance(p, q):
    return sum((x - y) ** 2 for x, y in zip(p, q)) ** 0.5


ours = draw(reader, os.path.join(work, "strips.png"))
print("strips: bulge %s, small %s, large %s" % (ours["bulge"], ours["small"], ours["large"]))
check(distance(ours["small"], ours["large"]) > 100, "the two bubbles are drawn in different colours")
check(distance(ours["bulge"], ours["small"]) < 10,
      "the bulge is drawn in the small bubble's colour (%s)" % ours["bulge"])
# The same bubbles as polygons (the frames of before): the fan paints the bulge over.
fan = PVTrivialProducer()
fan.GetClientSideObject().SetOutput(polygons)
theirs = draw(fan, os.path.join(work, "polygons.png"))
print("polygons: bulge %s" % theirs["bulge"])
check(distance(theirs["bulge"], theirs["large"]) < 10,
      "as polygons the bulge would be painted in the large bubble's colour (%s)" % theirs["bulge"])
foamtest.finish()
