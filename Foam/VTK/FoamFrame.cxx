#include "FoamFrame.h"

#include "FoamGeometry.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>

namespace foam
{

namespace
{
void AddNumber(vtkPolyData* pd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  pd->GetFieldData()->AddArray(a);
}
} // namespace

void AddReportFieldData(vtkPolyData* pd, const EquilibriumReport& e)
{
  AddNumber(pd, "FoamRelaxConverged", e.converged ? 1.0 : 0.0);
  AddNumber(pd, "FoamRelaxIterations", e.sweeps);
  AddNumber(pd, "FoamRelaxSeconds", e.seconds);
  AddNumber(pd, "FoamRelaxMaxAreaError", e.maxAreaError);
  AddNumber(pd, "FoamRelaxMeanAreaError", e.meanAreaError);
  AddNumber(pd, "FoamRelaxMaxAngleErrorDegrees", e.maxAngleError);
  AddNumber(pd, "FoamRelaxMeanAngleErrorDegrees", e.meanAngleError);
  AddNumber(pd, "FoamRelaxEnergy", e.energy);
  AddNumber(pd, "FoamRelaxT1Flips", e.t1Flips);
  AddNumber(pd, "FoamRelaxT1Refused", e.t1Refused);
  AddNumber(pd, "FoamRelaxT1FlipBacks", e.t1FlipBacks);
}

void AddFrameFieldData(vtkPolyData* pd, const CoarseningOptions& o, const FrameInfo& f)
{
  vtkFieldData* fd = pd->GetFieldData();
  auto number = [&](const char* name, double value) { AddNumber(pd, name, value); };
  vtkNew<vtkStringArray> gas;
  gas->SetName("FoamGasModel");
  gas->InsertNextValue(GasModelName(o.gas));
  fd->AddArray(gas);
  const StepReport& r = f.report;
  number("FoamTime", f.time);
  number("FoamStep", f.step);
  number("FoamGamma", o.equilibrium.gamma);
  number("FoamKappa", o.kappa);
  number("FoamDt", o.dt);
  number("FoamTDist", o.equilibrium.t1Distance);
  number("FoamTArea", o.t2Area);
  number("FoamStepT1", r.T1());
  number("FoamStepT2", r.T2());
  number("FoamStepLenses", r.lenses);
  number("FoamStepCollapses", r.collapses);
  number("FoamStepRefused", r.refused + r.equilibrium.t1Refused);
  number("FoamTotalT1", static_cast<double>(f.t1Total));
  number("FoamTotalT2", static_cast<double>(f.t2Total));
  AddReportFieldData(pd, r.equilibrium);
}

vtkSmartPointer<vtkPolyData> FramePolyData(
  const Mesh& mesh, const CoarseningOptions& options, const FrameInfo& frame)
{
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(mesh);
  AddFrameFieldData(pd, options, frame);
  return pd;
}

vtkSmartPointer<vtkPolyData> FilmsPolyData(const Mesh& m, const PolyDataOptions& options)
{
  const Index ne = m.NumberOfFilms();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> junction;
  junction->SetName("Junction");
  vtkNew<vtkDoubleArray> curvature;
  curvature->SetName("Curvature");
  curvature->SetNumberOfValues(ne);
  vtkNew<vtkDoubleArray> length;
  length->SetName("Length");
  length->SetNumberOfValues(ne);
  vtkNew<vtkTypeInt64Array> ids;
  ids->SetName("BubbleIds");
  ids->SetNumberOfComponents(2);
  ids->SetNumberOfTuples(ne);
  for (Index e = 0; e < ne; ++e)
  {
    const Index h = 2 * e;
    const Vec2 a = m.junctions[m.Origin(h)].pos;
    const Vec2 c = m.Chord(h);
    const Vec2 b = a + c;
    const double L = std::hypot(c.x, c.y);
    const double theta = m.bulges[e];
    const int segs = ArcSegments(theta, L, options);
    lines->InsertNextCell(segs + 1);
    for (int i = 0; i <= segs; ++i)
    {
      const Vec2 p = i == 0 ? a : (i == segs ? b : ArcPoint(a, b, theta, double(i) / segs));
      lines->InsertCellPoint(points->InsertNextPoint(p.x, p.y, 0.0));
      junction->InsertNextValue(i == 0 || i == segs ? 1 : 0);
    }
    curvature->SetValue(e, L > 0.0 ? 2.0 * std::sin(theta) / L : 0.0);
    length->SetValue(e, ArcLength(theta, L));
    const Index left = m.Face(h), right = m.Face(h + 1);
    ids->SetTypedComponent(e, 0, m.IsGhost(left) ? -1 : m.cells[left].id);
    ids->SetTypedComponent(e, 1, m.IsGhost(right) ? -1 : m.cells[right].id);
  }
  vtkSmartPointer<vtkPolyData> pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetLines(lines);
  pd->GetPointData()->AddArray(junction);
  pd->GetCellData()->AddArray(curvature);
  pd->GetCellData()->AddArray(length);
  pd->GetCellData()->AddArray(ids);
  return pd;
}

} // namespace foam
