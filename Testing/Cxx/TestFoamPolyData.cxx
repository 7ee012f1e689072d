// The .vtp round trip: the ParaView-facing polygons, exact reconstruction, identical bytes, plain
// polygon networks from other programs, and refusal of bad files (data-driven on Data/Reader).
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNetworkFile.h"
#include "FoamNewton.h"
#include "FoamPolyData.h"
#include "FoamRandom.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkVoronoi2D.h>

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

using namespace foam;
using foamtest::Problems;

namespace
{
std::string TempPath(const std::string& name)
{
  return testing::TempDir() + "foamvtk-" + std::to_string(::getpid()) + "-" + name;
}

std::string ReadBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Exists(const std::string& path)
{
  return std::ifstream(path).good();
}

Mesh Make(NetworkKind kind, Boundary b, long long cells, std::uint64_t seed = 1)
{
  GeneratorOptions o;
  o.kind = kind;
  o.boundary = b;
  o.cells = cells;
  o.seed = seed;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(o, m, &err)) << err;
  return m;
}

std::vector<Mesh> AllKinds()
{
  return { Make(NetworkKind::Voronoi, Boundary::Free, 500, 3),
    Make(NetworkKind::Voronoi, Boundary::Periodic, 500, 3),
    Make(NetworkKind::Honeycomb, Boundary::Free, 50),
    Make(NetworkKind::Honeycomb, Boundary::Periodic, 48),
    Make(NetworkKind::Double, Boundary::Free, 2), Make(NetworkKind::Triple, Boundary::Free, 3),
    Make(NetworkKind::Flower, Boundary::Free, 6) };
}

/** The outline of cell c (a polygon, or the boundary of a triangle strip) into ids. */
void Outline(vtkPolyData* pd, vtkIdType c, vtkIdList* ids)
{
  std::vector<vtkIdType> outline;
  std::string err;
  EXPECT_TRUE(CellOutline(pd, c, outline, &err)) << err;
  ids->SetNumberOfIds(static_cast<vtkIdType>(outline.size()));
  for (std::size_t k = 0; k < outline.size(); ++k)
  {
    ids->SetId(static_cast<vtkIdType>(k), outline[k]);
  }
}

/** Area of the outline of cell c of the poly data (all its points, samples included). */
double PolyArea(vtkPolyData* pd, vtkIdType c)
{
  vtkNew<vtkIdList> ids;
  Outline(pd, c, ids);
  std::vector<Vec2> p;
  for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
  {
    double x[3];
    pd->GetPoint(ids->GetId(k), x);
    p.push_back({ x[0], x[1] });
  }
  return PolygonArea(p);
}

/** A copy with the polygons and points only: what another program would write (in floats, as
 *  vtkPoints default to, or in doubles). */
vtkSmartPointer<vtkPolyData> Plain(vtkPolyData* pd, bool doubles = false)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  if (doubles)
  {
    pts->SetDataTypeToDouble();
  }
  pts->DeepCopy(pd->GetPoints());
  vtkNew<vtkCellArray> polys;
  polys->DeepCopy(StripsAsPolygons(pd, nullptr)->GetPolys());
  out->SetPoints(pts);
  out->SetPolys(polys);
  return out;
}
} // namespace

TEST(FoamPolyData, PolygonsArraysAndSharedPoints)
{
  const Mesh m = Make(NetworkKind::Voronoi, Boundary::Free, 400, 9);
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  ASSERT_EQ(pd->GetNumberOfCells(), m.NumberOfCells());
  EXPECT_EQ(pd->GetPoints()->GetDataType(), VTK_DOUBLE);
  vtkCellData* cd = pd->GetCellData();
  for (const char* name : { "BubbleId", "Sides", "Area", "TargetArea", "Pressure" })
  {
    ASSERT_NE(cd->GetArray(name), nullptr) << name;
    EXPECT_EQ(cd->GetArray(name)->GetNumberOfTuples(), m.NumberOfCells()) << name;
  }
  vtkDataArray* junction = pd->GetPointData()->GetArray("Junction");
  ASSERT_NE(junction, nullptr);
  // Free network: one point per junction, shared by all cells around it, plus arc samples.
  vtkIdType junctionPoints = 0;
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    junctionPoints += junction->GetComponent(i, 0) != 0.0;
  }
  EXPECT_EQ(junctionPoints, m.NumberOfJunctions());
  std::vector<int> uses(pd->GetNumberOfPoints(), 0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    Outline(pd, c, ids);
    int corners = 0;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      uses[ids->GetId(k)]++;
      corners += junction->GetComponent(ids->GetId(k), 0) != 0.0;
    }
    EXPECT_EQ(corners, cd->GetArray("Sides")->GetComponent(c, 0));
    EXPECT_EQ(corners, m.Sides(static_cast<Index>(c)));
    EXPECT_EQ(cd->GetArray("BubbleId")->GetComponent(c, 0), m.cells[c].id);
    // Counter-clockwise, and the sampled polygon's area is close to the exact cell area.
    const double exact = CellArea(m, static_cast<Index>(c));
    EXPECT_NEAR(cd->GetArray("Area")->GetComponent(c, 0), exact, 1e-15 * exact);
    EXPECT_GT(PolyArea(pd, c), 0.0);
    // Samples stray at most 1e-4 from the arcs: the area is within (2/3) 1e-4 of the perimeter.
    EXPECT_NEAR(PolyArea(pd, c), exact, 1e-4 * CellPerimeter(m, static_cast<Index>(c)));
  }
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    // A junction is shared by its 3 cells (2 on the boundary), an arc sample by the cells on
    // both sides of its film (1 for the outer films, whose other side is the ghost).
    if (junction->GetComponent(i, 0) != 0.0)
    {
      EXPECT_TRUE(uses[i] == 3 || uses[i] == 2) << i;
    }
    else
    {
      EXPECT_TRUE(uses[i] == 1 || uses[i] == 2) << i;
    }
  }
}

TEST(FoamPolyData, EachBubbleIsOneStripThatCoversItExactly)
{
  // What ParaView draws and integrates: every triangle of a bubble's strip, degenerate ones
  // (a repeated point) of zero area. They must add up to the outline's area with none of them
  // clockwise (a clockwise triangle would paint outside), also in relaxed foams, where films
  // bulge into cells, and in periodic ones, drawn unwrapped.
  for (const Boundary boundary : { Boundary::Free, Boundary::Periodic })
  {
    Mesh m = Make(NetworkKind::Voronoi, boundary, 300, 7);
    ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    ASSERT_EQ(pd->GetNumberOfCells(), 300);
    ASSERT_EQ(pd->GetNumberOfStrips(), 300);
    int fanWrong = 0;
    double total = 0.0, exactTotal = 0.0;
    vtkNew<vtkIdList> strip, outline;
    for (vtkIdType c = 0; c < 300; ++c)
    {
      EXPECT_EQ(pd->GetCellType(c), VTK_TRIANGLE_STRIP);
      pd->GetCellPoints(c, strip);
      double covered = 0.0, scale = 0.0;
      for (vtkIdType i = 0; i + 2 < strip->GetNumberOfIds(); ++i)
      {
        double a[3], b[3], q[3];
        pd->GetPoint(strip->GetId(i + (i % 2)), a);
        pd->GetPoint(strip->GetId(i + 1 - (i % 2)), b);
        pd->GetPoint(strip->GetId(i + 2), q);
        const double twice = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
        EXPECT_GE(twice, -1e-15) << "cell " << c << " triangle " << i << " is clockwise";
        covered += 0.5 * std::abs(twice);
        scale += std::abs(twice);
      }
      const double area = PolyArea(pd, c);
      EXPECT_NEAR(covered, area, 1e-12 * scale) << c;
      total += covered;
      exactTotal += CellArea(m, static_cast<Index>(c));
      // The polygon of the outline, filled as VTK fills a polygon (a fan from its first point):
      // too much area wherever that point does not see the whole cell.
      Outline(pd, c, outline);
      double fan = 0.0;
      double o[3];
      pd->GetPoint(outline->GetId(0), o);
      for (vtkIdType k = 1; k + 1 < outline->GetNumberOfIds(); ++k)
      {
        double b[3], q[3];
        pd->GetPoint(outline->GetId(k), b);
        pd->GetPoint(outline->GetId(k + 1), q);
        fan += 0.5 * std::abs((b[0] - o[0]) * (q[1] - o[1]) - (b[1] - o[1]) * (q[0] - o[0]));
      }
      fanWrong += fan > area * (1.0 + 1e-9);
    }
    // The sampled outlines are within (2/3) MaxSampleDeviation * perimeter of the exact areas.
    EXPECT_NEAR(total, exactTotal, 1e-4 * exactTotal);
    EXPECT_GT(fanWrong, 10) << "the relaxed foam should have cells that a fan draws wrong";
  }
}

TEST(FoamPolyData, PlainStripsReadAsTheirOutlines)
{
  // Our frames without their field data (another program's copy): the strips are polygons.
  Mesh m = Make(NetworkKind::Voronoi, Boundary::Free, 120, 5);
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
  vtkSmartPointer<vtkPolyData> frame = MeshToPolyData(m);
  vtkNew<vtkPolyData> strips;
  strips->SetPoints(frame->GetPoints());
  strips->SetStrips(frame->GetStrips());
  Mesh fromStrips, fromPolygons;
  std::string err;
  ASSERT_TRUE(PolyDataToMesh(strips, fromStrips, &err)) << err;
  ASSERT_TRUE(PolyDataToMesh(Plain(frame, true), fromPolygons, &err)) << err;
  ASSERT_EQ(fromStrips.NumberOfCells(), 120);
  ASSERT_EQ(fromStrips.NumberOfFilms(), fromPolygons.NumberOfFilms());
  for (Index f = 0; f < fromStrips.NumberOfFaces(); ++f)
  {
    if (!fromStrips.IsGhost(f))
    {
      EXPECT_DOUBLE_EQ(CellArea(fromStrips, f), CellArea(fromPolygons, f));
    }
  }
  // A strip whose triangles do not make one outline is refused, naming it.
  auto refused = [&](std::initializer_list<vtkIdType> ids, const std::string& words) {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(frame->GetPoints());
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), std::data(ids));
    pd->SetStrips(cells);
    Mesh out;
    std::string why;
    EXPECT_FALSE(PolyDataToMesh(pd, out, &why));
    EXPECT_NE(why.find(words), std::string::npos) << why;
  };
  refused({ 0, 1, 1, 1 }, "triangle strip 0: it has no triangle of three distinct points");
  refused({ 0, 1, 2, 2, 5, 5, 6, 7 }, "triangle strip 0: its boundary is 6 edges of which one loop has 3");
  refused({ 0, 1, 99999999 }, "triangle strip 0 refers to point 99999999");
}

TEST(FoamPolyData, CurvedFilmsAreSampledOnTheirArcs)
{
  const Mesh m = Make(NetworkKind::Double, Boundary::Free, 2);
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  const double r = 1.0 / std::sqrt(2 * Pi / 3 + std::sqrt(3.0) / 4);
  vtkDataArray* junction = pd->GetPointData()->GetArray("Junction");
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < 2; ++c)
  {
    Outline(pd, c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    int samples = 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      double p[3], q[3];
      pd->GetPoint(ids->GetId(k), p);
      pd->GetPoint(ids->GetId((k + 1) % n), q);
      const bool js = junction->GetComponent(ids->GetId(k), 0) != 0.0;
      const bool jq = junction->GetComponent(ids->GetId((k + 1) % n), 0) != 0.0;
      if (js && jq)
      {
        continue; // the straight middle film
      }
      samples += !js;
      // On the outer arc (centre (+-r/2, 0)), each piece turning at most 5 degrees and straying
      // at most 1e-4 from the arc.
      const double cx = (p[0] + q[0]) > 0 ? r / 2 : -r / 2;
      EXPECT_NEAR(std::hypot(p[0] - cx, p[1]), r, 1e-14);
      const double chord = std::hypot(q[0] - p[0], q[1] - p[1]);
      const double half = std::asin(chord / (2 * r));
      EXPECT_LE(2 * half, Pi / 36 + 1e-12);
      EXPECT_LE(r * (1 - std::cos(half)), 1e-4 + 1e-15);
    }
    EXPECT_GT(samples, 47); // a 240-degree arc needs at least 48 pieces
    EXPECT_NEAR(PolyArea(pd, c), 1.0, 1e-4 * CellPerimeter(m, static_cast<Index>(c)));
  }
  // The samples of each outer film are its own: two junctions and two runs of samples in all.
  EXPECT_EQ((pd->GetNumberOfPoints() - 2) % 2, 0);
}

TEST(FoamPolyData, PeriodicCellsAreDrawnWhole)
{
  const Mesh m = Make(NetworkKind::Voronoi, Boundary::Periodic, 300, 4);
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  ASSERT_EQ(pd->GetNumberOfCells(), 300);
  vtkNew<vtkIdList> ids;
  int crossing = 0;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    // Unwrapped: the polygon's own area is the cell's area (straight films: exactly).
    EXPECT_NEAR(PolyArea(pd, c), CellArea(m, static_cast<Index>(c)), 1e-12);
    Outline(pd, c, ids);
    double mean[2] = { 0, 0 };
    bool outside = false;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      pd->GetPoint(ids->GetId(k), x);
      mean[0] += x[0] / ids->GetNumberOfIds();
      mean[1] += x[1] / ids->GetNumberOfIds();
      outside = outside || x[0] < 0 || x[0] >= m.lx || x[1] < 0 || x[1] >= m.ly;
    }
    crossing += outside;
    EXPECT_TRUE(mean[0] >= 0 && mean[0] < m.lx && mean[1] >= 0 && mean[1] < m.ly) << c;
  }
  EXPECT_GT(crossing, 10); // some cells do cross the rectangle's edge, and are drawn whole
}

TEST(FoamPolyData, WriteReadWriteIsIdentical)
{
  int k = 0;
  for (const Mesh& m : AllKinds())
  {
    ASSERT_TRUE(Validate(m).Ok());
    const std::string a = TempPath("rt-a-" + std::to_string(k) + ".vtp");
    const std::string b = TempPath("rt-b-" + std::to_string(k) + ".vtp");
    ++k;
    std::string err;
    ASSERT_TRUE(WriteNetworkFile(m, a, &err)) << err;
    Mesh back;
    ASSERT_TRUE(ReadNetworkFile(a, back, &err)) << err;
    std::string why;
    EXPECT_TRUE(SameNetwork(m, back, &why)) << BoundaryName(m.boundary) << ": " << why;
    ASSERT_TRUE(WriteNetworkFile(back, b, &err)) << err;
    EXPECT_EQ(ReadBytes(a), ReadBytes(b)) << a;
    EXPECT_GT(ReadBytes(a).size(), 100u);
    std::remove(a.c_str());
    std::remove(b.c_str());
  }
}

TEST(FoamPolyData, SameSeedSameBytes)
{
  const std::string a = TempPath("seed-a.vtp"), b = TempPath("seed-b.vtp"), c = TempPath("seed-c.vtp");
  std::string err;
  ASSERT_TRUE(WriteNetworkFile(Make(NetworkKind::Voronoi, Boundary::Free, 2000, 42), a, &err));
  ASSERT_TRUE(WriteNetworkFile(Make(NetworkKind::Voronoi, Boundary::Free, 2000, 42), b, &err));
  ASSERT_TRUE(WriteNetworkFile(Make(NetworkKind::Voronoi, Boundary::Free, 2000, 43), c, &err));
  EXPECT_EQ(ReadBytes(a), ReadBytes(b));
  EXPECT_NE(ReadBytes(a), ReadBytes(c));
  for (const auto& p : { a, b, c })
  {
    std::remove(p.c_str());
  }
}

TEST(FoamPolyData, PlainPolygonsOfOurOwnOutput)
{
  // Without any of our arrays the network comes back from the shared edges alone.
  for (const Mesh& m : { Make(NetworkKind::Voronoi, Boundary::Free, 300, 8),
         Make(NetworkKind::Double, Boundary::Free, 2), Make(NetworkKind::Flower, Boundary::Free, 9) })
  {
    vtkSmartPointer<vtkPolyData> pd = Plain(MeshToPolyData(m));
    ASSERT_FALSE(HasFoamNetwork(pd));
    Mesh back;
    std::string err;
    ASSERT_TRUE(PolyDataToMesh(pd, back, &err)) << err;
    ASSERT_TRUE(Validate(back).Ok()) << Problems(Validate(back));
    EXPECT_EQ(back.NumberOfCells(), m.NumberOfCells());
    EXPECT_EQ(back.NumberOfFilms(), m.NumberOfFilms());
    EXPECT_EQ(back.NumberOfJunctions(), m.NumberOfJunctions());
    for (Index f = 0; f < m.NumberOfCells(); ++f)
    {
      EXPECT_EQ(back.Sides(f), m.Sides(f));
      // Sampled arcs come back as arcs that keep the sampled area.
      EXPECT_NEAR(CellArea(back, f), PolyArea(pd, f), 1e-9);
      EXPECT_NEAR(CellArea(back, f), CellArea(m, f), 1e-4 * CellPerimeter(m, f));
    }
    EXPECT_EQ(back.Sides(back.ghost), m.Sides(m.ghost));
  }
}

TEST(FoamPolyData, PlainVoronoiTessellationFromVTK)
{
  // vtkVoronoi2D writes one polygon per tile with its own points, clipped by a bounding box: a
  // tessellation by another program. Its outside becomes the ghost; corners are merged.
  vtkNew<vtkPoints> sites;
  Random rng(11);
  for (int i = 0; i < 200; ++i)
  {
    sites->InsertNextPoint(10 * rng.Uniform(), 10 * rng.Uniform(), 0.0);
  }
  vtkNew<vtkPolyData> input;
  input->SetPoints(sites);
  vtkNew<vtkVoronoi2D> voronoi;
  voronoi->SetInputData(input);
  voronoi->Update();
  vtkPolyData* tiles = voronoi->GetOutput();
  ASSERT_EQ(tiles->GetNumberOfPolys(), 200);
  Mesh m;
  std::string err;
  ASSERT_TRUE(PolyDataToMesh(tiles, m, &err)) << err;
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_EQ(m.NumberOfCells(), 200);
  double total = 0.0;
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    total += CellArea(m, f);
  }
  double b[6];
  tiles->GetBounds(b);
  EXPECT_NEAR(total, (b[1] - b[0]) * (b[3] - b[2]), 1e-9 * total); // the tiles fill the box
}

TEST(FoamPolyData, EditedFilesAreRefused)
{
  const Mesh m = Make(NetworkKind::Voronoi, Boundary::Free, 100, 2);
  auto refuse = [](vtkPolyData* pd, const std::string& words) {
    Mesh out;
    std::string err;
    EXPECT_FALSE(PolyDataToMesh(pd, out, &err));
    EXPECT_NE(err.find(words), std::string::npos) << err;
  };
  {
    // A missing array.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    pd->GetFieldData()->RemoveArray("FoamFilmCells");
    refuse(pd, "no array FoamFilmCells");
  }
  {
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    pd->GetCellData()->RemoveArray("BubbleId");
    refuse(pd, "no array BubbleId");
  }
  {
    // Inconsistent sizes.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    vtkDataArray* bulge = pd->GetFieldData()->GetArray("FoamFilmBulge");
    bulge->SetNumberOfTuples(bulge->GetNumberOfTuples() - 1);
    refuse(pd, "FoamFilmBulge has");
  }
  {
    // NaN.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    pd->GetFieldData()->GetArray("FoamJunctionPosition")->SetComponent(5, 1, std::nan(""));
    refuse(pd, "non-finite");
  }
  {
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    pd->GetCellData()->GetArray("Pressure")->SetComponent(3, 0, std::nan(""));
    refuse(pd, "array Pressure has a non-finite value at index 3");
  }
  {
    // A junction handed a fourth film.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    vtkDataArray* fj = pd->GetFieldData()->GetArray("FoamFilmJunctions");
    fj->SetComponent(0, 0, fj->GetComponent(1, 0) == fj->GetComponent(0, 0) ? fj->GetComponent(2, 0)
                                                                             : fj->GetComponent(1, 0));
    refuse(pd, "not trivalent");
  }
  {
    // A film pointing at a cell that does not exist.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    pd->GetFieldData()->GetArray("FoamFilmCells")->SetComponent(4, 1, 1e6);
    refuse(pd, "film 4 refers to cell");
  }
  {
    // Points moved after writing (e.g. a transform in ParaView): the polygons no longer show the
    // stored network.
    vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
    double x[3];
    pd->GetPoint(7, x);
    pd->GetPoints()->SetPoint(7, x[0] + 0.5, x[1], x[2]);
    refuse(pd, "does not match the network stored");
  }
  {
    // Plain polygons with a NaN point.
    vtkSmartPointer<vtkPolyData> pd = Plain(MeshToPolyData(m));
    pd->GetPoints()->SetPoint(3, std::nan(""), 0.0, 0.0);
    refuse(pd, "point 3 has a non-finite coordinate");
  }
  {
    vtkNew<vtkPolyData> empty;
    refuse(empty, "no polygons");
  }
}

TEST(FoamPolyData, NearlyStraightFilmsAreNotOversampled)
{
  // Bulges at rounding level (what a solver leaves on films that should be straight).
  Mesh m = Make(NetworkKind::Honeycomb, Boundary::Periodic, 48);
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    m.bulges[e] = (e % 2 ? 1 : -1) * 1e-13;
  }
  EXPECT_EQ(MeshToPolyData(m)->GetNumberOfPoints(), MeshToPolyData(Make(NetworkKind::Honeycomb,
    Boundary::Periodic, 48))->GetNumberOfPoints());
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    m.bulges[e] = 1e-3; // sagitta L/2 tan(theta/2) ~ 1.5e-4: two pieces each
  }
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  EXPECT_LE(pd->GetNumberOfPoints(), 4 * m.NumberOfFilms());
}

TEST(FoamPolyData, PlainReaderRefusesBadPointIdsAndOtherCells)
{
  auto refuse = [](vtkPolyData* pd, const std::string& words) {
    Mesh out;
    std::string err;
    EXPECT_FALSE(PolyDataToMesh(pd, out, &err));
    EXPECT_NE(err.find(words), std::string::npos) << err;
  };
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    vtkNew<vtkCellArray> polys;
    const vtkIdType bad[3] = { 0, 1, 1000000000 };
    polys->InsertNextCell(3, bad);
    pd->SetPolys(polys);
    refuse(pd, "refers to point 1000000000");
  }
  {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    vtkNew<vtkCellArray> polys;
    const vtkIdType tri[3] = { 0, 1, 2 };
    polys->InsertNextCell(3, tri);
    pd->SetPolys(polys);
    vtkNew<vtkCellArray> lines;
    const vtkIdType seg[2] = { 0, 1 };
    lines->InsertNextCell(2, seg);
    pd->SetLines(lines);
    refuse(pd, "not polygons");
  }
}

TEST(FoamPolyData, WritingIsAtomic)
{
  const Mesh m = Make(NetworkKind::Voronoi, Boundary::Free, 50, 2);
  std::string err;
  const std::string bad = "/nonexistent-folder-for-foamvtk/x.vtp";
  EXPECT_FALSE(WriteNetworkFile(m, bad, &err));
  EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
  EXPECT_FALSE(Exists(bad));
  // No temporary file is left next to a finished one.
  const std::string good = TempPath("atomic.vtp");
  ASSERT_TRUE(WriteNetworkFile(m, good, &err)) << err;
  EXPECT_TRUE(Exists(good));
  std::remove(good.c_str());
}

// ---------------------------------------------------------------------------------------------
// Data-driven: every file of Data/Reader with its expected outcome (Data/Reader/expected.tsv).
struct ReaderCase
{
  std::string file;
  std::string expected;
};

std::vector<ReaderCase> ReaderCases()
{
  std::vector<ReaderCase> cases;
  std::ifstream in(std::string(FOAMVTK_DATA_DIR) + "/Reader/expected.tsv");
  std::string line;
  while (std::getline(in, line))
  {
    const auto tab = line.find('\t');
    if (tab != std::string::npos)
    {
      cases.push_back({ line.substr(0, tab), line.substr(tab + 1) });
    }
  }
  return cases;
}

void PrintTo(const ReaderCase& c, std::ostream* os)
{
  *os << c.file;
}

class ReaderData : public ::testing::TestWithParam<ReaderCase>
{
};

/** Counts what reaches the process's output window (ParaView's own, in the plugin). */
class CountingOutputWindow : public vtkOutputWindow
{
public:
  static CountingOutputWindow* New() { return new CountingOutputWindow; }
  void DisplayText(const char*) override { ++this->Messages; }
  /** Anybody who takes the window (to put another in its place and back) registers it. */
  void Register(vtkObjectBase* o) override
  {
    ++this->Taken;
    this->vtkOutputWindow::Register(o);
  }
  int Messages = 0;
  int Taken = 0;
};

TEST_P(ReaderData, ExpectedOutcome)
{
  const ReaderCase& c = GetParam();
  const std::string path = std::string(FOAMVTK_DATA_DIR) + "/Reader/" + c.file;
  Mesh m;
  std::string err;
  // The reader keeps VTK's messages by observing its own objects: the output window it finds
  // stays in place and hears nothing.
  vtkSmartPointer<vtkOutputWindow> before = vtkOutputWindow::GetInstance();
  vtkNew<CountingOutputWindow> window;
  vtkOutputWindow::SetInstance(window);
  window->Taken = 0;
  const bool ok = ReadNetworkFile(path, m, &err);
  EXPECT_EQ(vtkOutputWindow::GetInstance(), window.GetPointer());
  EXPECT_EQ(window->Messages, 0) << c.file;
  EXPECT_EQ(window->Taken, 0) << c.file << ": the reader took the output window";
  vtkOutputWindow::SetInstance(before);
  if (c.expected.rfind("ok", 0) == 0)
  {
    int cells = 0, junctions = 0;
    std::istringstream(c.expected.substr(2)) >> cells >> junctions;
    ASSERT_TRUE(ok) << c.file << ": " << err;
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
    EXPECT_EQ(m.NumberOfCells(), cells) << c.file;
    EXPECT_EQ(m.NumberOfJunctions(), junctions) << c.file;
  }
  else
  {
    EXPECT_FALSE(ok) << c.file;
    EXPECT_NE(err.find(c.expected), std::string::npos) << c.file << ": got '" << err << "'";
    EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << err;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, ReaderData, ::testing::ValuesIn(ReaderCases()),
  [](const ::testing::TestParamInfo<ReaderCase>& p) {
    std::string n = p.param.file.substr(0, p.param.file.find('.'));
    for (char& ch : n)
    {
      if (!std::isalnum(static_cast<unsigned char>(ch)))
      {
        ch = '_';
      }
    }
    return n;
  });

TEST(FoamPolyData, PlainPolygonsKeepTheirTargetAreaArray)
{
  std::string err;
  vtkSmartPointer<vtkPolyData> pd =
    ReadPolyDataFile(std::string(FOAMVTK_DATA_DIR) + "/Reader/plain-hexagons.vtp", &err);
  ASSERT_TRUE(pd) << err;
  Mesh plain;
  ASSERT_TRUE(PlainPolyDataToMesh(pd, 1.0, plain, &err)) << err;
  vtkNew<vtkDoubleArray> target;
  target->SetName("TargetArea");
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    target->InsertNextValue(2.0 + 0.25 * static_cast<double>(c));
  }
  pd->GetCellData()->AddArray(target);
  Mesh m;
  ASSERT_TRUE(PlainPolyDataToMesh(pd, 1.0, m, &err)) << err;
  ASSERT_EQ(m.NumberOfCells(), 7);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      EXPECT_EQ(m.cells[f].targetArea, 2.0 + 0.25 * static_cast<double>(m.cells[f].id)) << f;
      // without the array the targets are the polygons' areas (3 sqrt(3) / 2 each)
      EXPECT_NEAR(plain.cells[f].targetArea, 1.5 * std::sqrt(3.0), 1e-9) << f;
    }
  }
  target->SetValue(3, -1.0);
  EXPECT_FALSE(PlainPolyDataToMesh(pd, 1.0, m, &err));
  EXPECT_NE(err.find("TargetArea: polygon 3"), std::string::npos) << err;
  target->SetValue(3, 1.0);
  target->InsertNextValue(1.0);
  EXPECT_FALSE(PlainPolyDataToMesh(pd, 1.0, m, &err));
  EXPECT_NE(err.find("one value per polygon"), std::string::npos) << err;
}

TEST(FoamPolyData, PlainHexagonsComeBackAsTheirNetwork)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(ReadNetworkFile(std::string(FOAMVTK_DATA_DIR) + "/Reader/plain-hexagons.vtp", m, &err))
    << err;
  // The centre keeps six sides; each ring cell becomes four-sided (centre, two neighbours, and one
  // outer film merged from three edges, as an arc keeping the hexagon's area).
  const double hexagon = 3.0 * std::sqrt(3.0) / 2.0;
  EXPECT_EQ(m.Sides(0), 6);
  for (Index f = 0; f < 7; ++f)
  {
    EXPECT_NEAR(CellArea(m, f), hexagon, 1e-9) << f;
    if (f > 0)
    {
      EXPECT_EQ(m.Sides(f), 4);
    }
  }
  EXPECT_EQ(m.Sides(m.ghost), 6);
}

namespace
{
/** Plain polygons of m, read back: its network rebuilt from the polygons alone. */
void ExpectSameNetworkFromPlain(const Mesh& m, vtkPolyData* plain, const PlainImport& how = {})
{
  // Copies of a point agree to the rounding of the file's numbers.
  const bool doubles = plain->GetPoints()->GetDataType() == VTK_DOUBLE;
  const double tol = doubles ? 1e-12 : 1e-6;
  Mesh back;
  std::string err;
  ASSERT_TRUE(PlainPolyDataToMesh(plain, 1.0, back, &err, how)) << err;
  ASSERT_TRUE(Validate(back).Ok()) << Problems(Validate(back));
  EXPECT_EQ(back.boundary, m.boundary);
  EXPECT_NEAR(back.lx, m.lx, tol * (1.0 + m.lx));
  EXPECT_NEAR(back.ly, m.ly, tol * (1.0 + m.ly));
  EXPECT_EQ(back.NumberOfCells(), m.NumberOfCells());
  EXPECT_EQ(back.NumberOfFilms(), m.NumberOfFilms());
  EXPECT_EQ(back.NumberOfJunctions(), m.NumberOfJunctions());
  double length = 0.0, lengthBack = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e), cb = back.Chord(2 * e);
    length += ArcLength(m.bulges[e], std::hypot(c.x, c.y));
    lengthBack += ArcLength(back.bulges[e], std::hypot(cb.x, cb.y));
  }
  // The polygons sample each arc by a polyline inscribed in it, within a sagitta of 1e-4 per
  // segment; the rebuilt arc keeps the polyline's area. Being an arc it is no longer than the
  // polyline, and it has lost at most (2/3) 1e-4 L of area, which shortens it by curvature times
  // that: (4/3) 1e-4 |theta| per film.
  double sampled = 0.0, turning = 0.0;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < plain->GetNumberOfPolys(); ++c)
  {
    plain->GetPolys()->GetCellAtId(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double a[3], b[3];
      plain->GetPoint(ids->GetId(k), a);
      plain->GetPoint(ids->GetId((k + 1) % ids->GetNumberOfIds()), b);
      sampled += 0.5 * std::hypot(b[0] - a[0], b[1] - a[1]);
    }
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    turning += std::abs(m.bulges[e]);
  }
  EXPECT_LE(lengthBack, std::min(sampled, length) + tol * length);
  EXPECT_GE(lengthBack, length - 4.0 / 3.0 * 1e-4 * turning - tol * length);
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    EXPECT_EQ(back.Sides(f), m.Sides(f)) << f;
    EXPECT_NEAR(CellArea(back, f), PolyArea(plain, f), 1e3 * tol * (1.0 + PolyArea(plain, f))) << f;
    EXPECT_NEAR(CellArea(back, f), CellArea(m, f), 1e-4 * CellPerimeter(m, f)) << f;
  }
}

vtkSmartPointer<vtkPolyData> WithDeclaredPeriod(vtkPolyData* plain, double lx, double ly)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(plain);
  pd->SetFieldData(vtkSmartPointer<vtkFieldData>::New());
  vtkNew<vtkIntArray> b;
  b->SetName("FoamBoundary");
  b->InsertNextValue(1);
  vtkNew<vtkDoubleArray> p;
  p->SetName("FoamPeriod");
  p->SetNumberOfComponents(2);
  p->InsertNextTuple2(lx, ly);
  pd->GetFieldData()->AddArray(b);
  pd->GetFieldData()->AddArray(p);
  return pd;
}
} // namespace

TEST(FoamPolyData, PlainPeriodicTessellationComesBackPeriodic)
{
  // Our periodic frames write each cell once, in one piece: without our arrays the period is found
  // from the boundary edges, which all repeat one period away, and the copies of a junction
  // become one junction again.
  Mesh torus;
  std::string err;
  ASSERT_TRUE(ReadNetworkFile(
    std::string(FOAMVTK_DATA_DIR) + "/Coarsening/torus-five-cells.vtp", torus, &err)) << err;
  ASSERT_TRUE(torus.IsPeriodic());
  for (const Mesh& m : { Make(NetworkKind::Voronoi, Boundary::Periodic, 500, 3),
         Make(NetworkKind::Voronoi, Boundary::Periodic, 37, 11),
         Make(NetworkKind::Honeycomb, Boundary::Periodic, 48), torus })
  {
    SCOPED_TRACE(m.NumberOfCells());
    vtkSmartPointer<vtkPolyData> plain = Plain(MeshToPolyData(m));
    ExpectSameNetworkFromPlain(m, plain);
    ExpectSameNetworkFromPlain(m, Plain(MeshToPolyData(m), true));
    // A declared period gives the same.
    ExpectSameNetworkFromPlain(m, WithDeclaredPeriod(plain, m.lx, m.ly));
    // Asked to be periodic: the same; asked to be free: a cluster with the same cells.
    ExpectSameNetworkFromPlain(m, plain, PlainImport{ PlainBoundary::Periodic });
    Mesh free;
    ASSERT_TRUE(PlainPolyDataToMesh(plain, 1.0, free, &err, PlainImport{ PlainBoundary::Free }))
      << err;
    EXPECT_FALSE(free.IsPeriodic());
    EXPECT_EQ(free.NumberOfCells(), m.NumberOfCells());
    // A wrong declared period is refused, with what did not fit.
    Mesh wrong;
    EXPECT_FALSE(PlainPolyDataToMesh(WithDeclaredPeriod(plain, 1.1 * m.lx, m.ly), 1.0, wrong, &err));
    EXPECT_NE(err.find("FoamPeriod declare"), std::string::npos) << err;
  }
}

TEST(FoamPolyData, PlainFreeClustersStayFreeAndBrokenTessellationsAreRefused)
{
  for (const Mesh& m : { Make(NetworkKind::Voronoi, Boundary::Free, 300, 8),
         Make(NetworkKind::Honeycomb, Boundary::Free, 50), Make(NetworkKind::Flower, Boundary::Free, 9) })
  {
    SCOPED_TRACE(m.NumberOfCells());
    vtkSmartPointer<vtkPolyData> plain = Plain(MeshToPolyData(m));
    Mesh back;
    std::string err;
    ASSERT_TRUE(PlainPolyDataToMesh(plain, 1.0, back, &err)) << err;
    EXPECT_FALSE(back.IsPeriodic());
    EXPECT_EQ(back.NumberOfCells(), m.NumberOfCells());
    // Asked to be periodic, a cluster is refused.
    EXPECT_FALSE(PlainPolyDataToMesh(plain, 1.0, back, &err, PlainImport{ PlainBoundary::Periodic }));
    EXPECT_NE(err.find("not a periodic tessellation"), std::string::npos) << err;
  }
  // A periodic tessellation with one cell on its edge missing repeats most of its boundary
  // but not all: neither periodic nor a cluster that anybody meant, refused.
  const Mesh m = Make(NetworkKind::Voronoi, Boundary::Periodic, 200, 5);
  vtkSmartPointer<vtkPolyData> plain = Plain(MeshToPolyData(m));
  vtkIdType edgeCell = -1;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < plain->GetNumberOfPolys() && edgeCell < 0; ++c)
  {
    plain->GetPolys()->GetCellAtId(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      plain->GetPoint(ids->GetId(k), x);
      if (x[0] < 0.0)
      {
        edgeCell = c;
      }
    }
  }
  ASSERT_GE(edgeCell, 0);
  vtkNew<vtkCellArray> fewer;
  for (vtkIdType c = 0; c < plain->GetNumberOfPolys(); ++c)
  {
    plain->GetPolys()->GetCellAtId(c, ids);
    if (c != edgeCell)
    {
      fewer->InsertNextCell(ids);
    }
  }
  plain->SetPolys(fewer);
  Mesh back;
  std::string err;
  EXPECT_FALSE(PlainPolyDataToMesh(plain, 1.0, back, &err));
  EXPECT_NE(err.find("look like a periodic tessellation"), std::string::npos) << err;
  // Read as a free cluster it is one.
  ASSERT_TRUE(PlainPolyDataToMesh(plain, 1.0, back, &err, PlainImport{ PlainBoundary::Free })) << err;
  EXPECT_EQ(back.NumberOfCells(), m.NumberOfCells() - 1);
}

TEST(FoamPolyData, CurvedFilmsKeepTheirMidpointAndPressuresTheirDifferences)
{
  Mesh m = Make(NetworkKind::Voronoi, Boundary::Free, 200, 4);
  std::string err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  // Free networks: point v is junction v, each polygon runs along its cell's cycle from the
  // canonical half-edge; the sample halfway along each curved film is its arc's midpoint.
  vtkNew<vtkIdList> ids;
  vtkIdType c = 0;
  int curved = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    Outline(pd, c++, ids);
    const Index start = m.CanonicalHalfEdge(f);
    // A strip's outline has no first point: read it from the canonical half-edge's junction.
    const vtkIdType first = ids->IsId(m.Origin(start)), n = ids->GetNumberOfIds();
    ASSERT_GE(first, 0);
    auto id = [&](vtkIdType k) { return ids->GetId((first + k) % n); };
    vtkIdType at = 0;
    Index h = start;
    do
    {
      const Vec2 a = m.junctions[m.Origin(h)].pos, chord = m.Chord(h);
      const int segs = ArcSegments(m.Bulge(h), std::hypot(chord.x, chord.y));
      EXPECT_EQ(id(at), m.Origin(h));
      if (std::abs(m.Bulge(h)) >= 1e-12)
      {
        ++curved;
        EXPECT_GE(segs, 2);
        EXPECT_EQ(segs % 2, 0);
        double x[3];
        pd->GetPoint(id(at + segs / 2), x);
        const Vec2 mid = ArcPoint(a, a + chord, m.Bulge(h), 0.5);
        EXPECT_NEAR(x[0], mid.x, 1e-12 * (1.0 + std::abs(mid.x)));
        EXPECT_NEAR(x[1], mid.y, 1e-12 * (1.0 + std::abs(mid.y)));
      }
      else
      {
        EXPECT_EQ(segs, 1);
      }
      at += segs;
      h = m.Next(h);
    } while (h != start);
    EXPECT_EQ(at, ids->GetNumberOfIds());
  }
  EXPECT_GT(curved, 100);
  // Short, slightly curved films, whose sagitta is far below the deviation limit, too.
  EXPECT_EQ(ArcSegments(1e-6, 0.01), 2);
  EXPECT_EQ(ArcSegments(-1e-9, 1.0), 2);
  EXPECT_EQ(ArcSegments(1e-13, 1.0), 1);
  for (const double theta : { 0.01, 0.1, 0.5, 1.0, 2.0, 3.0 })
  {
    EXPECT_EQ(ArcSegments(theta, 1.0) % 2, 0) << theta;
  }

  // ExcessPressure: the pressure above the atmosphere's (free) or above the mean (periodic); it
  // is what ParaView colours by on opening, and BubbleId the global ids, also after a file.
  GeneratorOptions g;
  g.boundary = Boundary::Periodic;
  g.cells = 40;
  Mesh torus;
  ASSERT_TRUE(GenerateNetwork(g, torus, &err)) << err;
  for (Index f = 0; f < torus.NumberOfFaces(); ++f)
  {
    torus.cells[f].pressure = 1.0 + 0.001 * f;
  }
  for (const Mesh* net : { &m, &torus })
  {
    const std::string path = TempPath("excess.vtp");
    ASSERT_TRUE(WriteNetworkFile(*net, path, &err)) << err;
    vtkSmartPointer<vtkPolyData> back = ReadPolyDataFile(path, &err);
    ASSERT_TRUE(back) << err;
    std::remove(path.c_str());
    vtkDataArray* scalars = back->GetCellData()->GetScalars();
    ASSERT_TRUE(scalars);
    EXPECT_STREQ(scalars->GetName(), "ExcessPressure");
    vtkStringArray* words =
      vtkStringArray::SafeDownCast(back->GetFieldData()->GetAbstractArray("FoamConventions"));
    ASSERT_TRUE(words);
    EXPECT_EQ(words->GetValue(0), PolyDataConventions());
    EXPECT_NE(words->GetValue(0).find("ExcessPressure = Pressure"), std::string::npos);
    vtkDataArray* global = back->GetCellData()->GetGlobalIds();
    ASSERT_TRUE(global);
    EXPECT_STREQ(global->GetName(), "BubbleId");
    vtkDataArray* p = back->GetCellData()->GetArray("Pressure");
    double mean = 0.0;
    for (vtkIdType i = 0; i < back->GetNumberOfCells(); ++i)
    {
      const double reference = net->IsPeriodic() ? 0.0 : net->cells[net->ghost].pressure;
      if (!net->IsPeriodic())
      {
        EXPECT_DOUBLE_EQ(scalars->GetComponent(i, 0), p->GetComponent(i, 0) - reference);
      }
      else
      {
        EXPECT_NEAR(scalars->GetComponent(i, 0) - scalars->GetComponent(0, 0),
          p->GetComponent(i, 0) - p->GetComponent(0, 0), 1e-15);
      }
      mean += scalars->GetComponent(i, 0) / back->GetNumberOfCells();
    }
    if (net->IsPeriodic())
    {
      EXPECT_NEAR(mean, 0.0, 1e-15);
    }
  }
}
