# The ParaView GUI itself (paraview --script=THIS --exit, under xvfb-run): the plugin loads, Foam
# Coarsening is created, shown coloured by ExcessPressure as it opens, and moved in time. The
# GUI's exit code does not tell a failed script, so on success this writes the file named by
# FOAMVTK_GUI_OK, which the test then requires.
import os

from paraview.simple import *

LoadPlugin(os.environ["FOAMVTK_PLUGIN"], remote=False, ns=globals())
foam = FoamCoarsening(NumberOfCells=100, Seed=1, NumberOfSteps=5)
display = Show(foam)
Render()
coloured = display.ColorArrayName[1]
foam.UpdatePipeline(3.0)
later = foam.GetDataInformation(0).GetNumberOfCells()
foam.UpdatePipeline(0.0)
start = foam.GetDataInformation(0).GetNumberOfCells()
print("GUI: coloured by %s; %d bubbles at t = 0, %d at t = 3" % (coloured, start, later))
if coloured == "ExcessPressure" and start == 100 and 0 < later < start:
    with open(os.environ["FOAMVTK_GUI_OK"], "w") as f:
        f.write("ok\n")
