# The README's ParaView picture: a frame of a coarsening run as ParaView shows it on opening
# (bubbles coloured by their ExcessPressure), with its films drawn on top.
#   xvfb-run -a .paraview/root/usr/bin/pvbatch scripts/paraview-screenshot.py SERIES_DIR STEP OUT.png
import os
import sys

from paraview.simple import *

folder, step, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
bubbles = XMLPolyDataReader(FileName=[os.path.join(folder, "foam_%06d.vtp" % step)])
films = XMLPolyDataReader(FileName=[os.path.join(folder, "foam_films_%06d.vtp" % step)])
view = CreateView("RenderView")
view.ViewSize = [900, 700]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
shown = Show(bubbles, view)
ColorBy(shown, ("CELLS", "ExcessPressure"))
shown.RescaleTransferFunctionToDataRange(False, True)
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(GetColorTransferFunction("ExcessPressure"), view)
bar.TitleColor = bar.LabelColor = [0, 0, 0]
lines = Show(films, view)
lines.AmbientColor = lines.DiffuseColor = [0, 0, 0]
lines.LineWidth = 1.5
view.CameraParallelProjection = 1
view.ResetCamera(False)
SaveScreenshot(out, view, ImageResolution=[900, 700])
