#include "FoamFrame.h"

#include "FoamGeometry.h"
#include "FoamText.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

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
  AddNumber(pd, "FoamRelaxT1Batches", e.t1Batches);
  AddNumber(pd, "FoamRelaxVanishedCells", e.t2Removals + e.lensRemovals);
  AddNumber(pd, "FoamRelaxFactorizations", e.factorizations);
  AddNumber(pd, "FoamRelaxFallback", e.fallback ? 1.0 : 0.0);
  AddNumber(pd, "FoamRelaxStages", e.stages);
  AddNumber(pd, "FoamRelaxStartEstimated", e.startEstimated ? 1.0 : 0.0);
}

void AddFrameFieldData(vtkPolyData* pd, const CoarseningOptions& o, const FrameInfo& f)
{
  vtkFieldData* fd = pd->GetFieldData();
  auto number = [&](const char* name, double value) { AddNumber(pd, name, value); };
  vtkNew<vtkStringArray> gas;
  gas->SetName("FoamGasModel");
  gas->InsertNextValue(o.gas.Name());
  fd->AddArray(gas);
  const StepReport& r = f.report;
  number("FoamTime", f.time);
  number("FoamStep", f.step);
  number("FoamGamma", o.newton.gamma);
  number("FoamKappa", o.gas.kappa);
  number("FoamVonNeumannSlope", o.gas.VonNeumannSlope(o.newton.gamma));
  number("FoamDt", o.dt);
  number("FoamTDist", o.newton.t1.distance);
  number("FoamTArea", o.t2Area);
  number("FoamStepT1", r.T1());
  number("FoamStepT2", r.T2());
  number("FoamStepLenses", r.lenses);
  number("FoamStepCollapses", r.collapses);
  number("FoamStepRefused", r.refused + r.equilibrium.t1Refused);
  number("FoamStepParts", r.parts);
  number("FoamTotalT1", static_cast<double>(f.totals.t1));
  number("FoamTotalT2", static_cast<double>(f.totals.t2));
  vtkNew<vtkDoubleArray> vanished;
  vanished->SetName("FoamTotalVanishedBySides");
  const std::size_t n = std::max<std::size_t>(4, f.totals.vanishedBySides.size());
  vanished->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t k = 0; k < n; ++k)
  {
    vanished->SetValue(static_cast<vtkIdType>(k),
      k < f.totals.vanishedBySides.size() ? static_cast<double>(f.totals.vanishedBySides[k]) : 0.0);
  }
  fd->AddArray(vanished);
  AddReportFieldData(pd, r.equilibrium);
}

FrameInfo InfoOf(const CoarseningRun& run)
{
  FrameInfo f;
  f.step = run.Step();
  f.time = run.Time();
  f.report = run.LastReport();
  f.totals = run.RunTotals();
  return f;
}

std::vector<long long> ReadVanishedBySides(vtkPolyData* pd)
{
  vtkFieldData* fd = pd ? pd->GetFieldData() : nullptr;
  vtkDataArray* a = fd ? fd->GetArray("FoamTotalVanishedBySides") : nullptr;
  std::vector<long long> out;
  if (!a || a->GetNumberOfComponents() != 1 || a->GetNumberOfTuples() < 1 ||
    a->GetNumberOfTuples() > MaxVanishedSides)
  {
    return out;
  }
  for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k)
  {
    const double v = a->GetTuple1(k);
    if (!(v >= 0.0 && v < 9e15 && v == std::floor(v)))
    {
      return {}; // not counts
    }
    out.push_back(static_cast<long long>(v));
  }
  return out;
}

RunParameters ReadRunParameters(vtkPolyData* pd)
{
  RunParameters p;
  vtkFieldData* fd = pd ? pd->GetFieldData() : nullptr;
  auto number = [&](const char* name, double& out) {
    vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
    if (a && a->GetNumberOfTuples() == 1 && a->GetNumberOfComponents() == 1)
    {
      out = a->GetTuple1(0);
      return true;
    }
    return false;
  };
  vtkStringArray* gas = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray("FoamGasModel")) : nullptr;
  p.present = gas && gas->GetNumberOfValues() == 1 && ParseGasModel(gas->GetValue(0), p.gas.model) &&
    number("FoamKappa", p.gas.kappa) && number("FoamGamma", p.gamma) && number("FoamDt", p.dt) &&
    number("FoamTDist", p.tDist) && number("FoamTArea", p.tArea);
  double step = 0.0, time = 0.0, t1 = 0.0, t2 = 0.0;
  number("FoamStep", step);
  number("FoamTime", time);
  number("FoamTotalT1", t1);
  number("FoamTotalT2", t2);
  // Whole numbers in range only (casting 1e300 to an integer is undefined).
  p.step = std::isfinite(step) && std::abs(step) < 2e9 ? static_cast<int>(step) : 0;
  p.time = std::isfinite(time) ? time : 0.0;
  p.totals.t1 = std::isfinite(t1) && std::abs(t1) < 9e18 ? static_cast<long long>(t1) : 0;
  p.totals.t2 = std::isfinite(t2) && std::abs(t2) < 9e18 ? static_cast<long long>(t2) : 0;
  p.totals.vanishedBySides = ReadVanishedBySides(pd);
  return p;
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

bool CheckFilmsPolyData(vtkPolyData* films, const Mesh& m, std::string* error)
{
  if (!films)
  {
    return Fail(error, "no films");
  }
  const vtkIdType ne = films->GetNumberOfLines();
  if (films->GetNumberOfCells() != ne)
  {
    return Fail(error, Cat("the films have ", films->GetNumberOfCells() - ne,
      " cells that are not polylines"));
  }
  if (ne != m.NumberOfFilms())
  {
    return Fail(error, Cat("there are ", ne, " film lines for the network's ", m.NumberOfFilms(),
      " films"));
  }
  if (!CheckPlanarPoints(films, error))
  {
    return false;
  }
  vtkCellData* cd = films->GetCellData();
  std::unordered_set<std::int64_t> ids{ -1 };
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      ids.insert(m.cells[f].id);
    }
  }
  for (const char* name : { "Curvature", "Length", "BubbleIds" })
  {
    vtkDataArray* a = cd->GetArray(name);
    const int components = std::string(name) == "BubbleIds" ? 2 : 1;
    if (!a || a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != ne)
    {
      return Fail(error, Cat("the films have no cell array ", name, " of ", components,
        " component(s) per line"));
    }
    for (vtkIdType e = 0; e < ne; ++e)
    {
      for (int k = 0; k < components; ++k)
      {
        const double v = a->GetComponent(e, k);
        // (An id is compared only once it is a whole number in range: casting NaN or 1e300 to
        // an integer is undefined.)
        const bool ok = components == 2
          ? std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e18 &&
            ids.count(static_cast<std::int64_t>(v)) > 0
          : std::isfinite(v) && (name[0] != 'L' || v > 0.0);
        if (!ok)
        {
          return Fail(error, Cat("film ", e, " has ", name, " ", v));
        }
      }
    }
  }
  vtkNew<vtkIdList> pts;
  for (vtkIdType e = 0; e < ne; ++e)
  {
    films->GetLines()->GetCellAtId(e, pts);
    if (pts->GetNumberOfIds() < 2)
    {
      return Fail(error, Cat("film ", e, " has fewer than two points"));
    }
    for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
    {
      if (pts->GetId(k) < 0 || pts->GetId(k) >= films->GetNumberOfPoints())
      {
        return Fail(error, Cat("film ", e, " refers to point ", pts->GetId(k), ", which does not exist"));
      }
    }
  }
  return true;
}

} // namespace foam
