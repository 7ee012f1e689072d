"""Helpers of the FoamVTK plugin's pvbatch tests: argv is PLUGIN DATA_DIR [FOAM_EXECUTABLE]."""
import os
import sys
import tempfile

from paraview.simple import LoadPlugin

PLUGIN = sys.argv[1]
DATA = sys.argv[2]
FOAM = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
FAILURES = []


def load(ns):
    LoadPlugin(PLUGIN, remote=False, ns=ns)


def check(condition, what):
    print(("ok      " if condition else "FAILED  ") + what)
    if not condition:
        FAILURES.append(what)


def near(a, b, tol, what):
    check(abs(a - b) <= tol * max(1.0, abs(b)), "%s: %.17g against %.17g (tolerance %g)" % (what, a, b, tol))


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    return a.GetComponent(0, 0) if a else None


def column(table, name):
    a = table.GetColumnByName(name)
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())] if a else None


def summary(table):
    """quantity -> value of a summary table (ours, in ParaView or from foam analyze's CSV)."""
    q, v = column(table, "quantity"), column(table, "value")
    return dict(zip(q, [float(x) for x in v]))


def temporary():
    return tempfile.mkdtemp(prefix="foamvtk-pv-")


def finish():
    if FAILURES:
        print("%d check(s) failed" % len(FAILURES))
        sys.exit(1)
    print("all checks passed")
    sys.exit(0)
