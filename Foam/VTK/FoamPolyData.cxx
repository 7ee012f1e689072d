#include "FoamPolyData.h"

#include "FoamGeometry.h"
#include "FoamText.h"
#include "FoamTriangulate.h"
#include "FoamValidate.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCleanPolyData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <unordered_set>

namespace foam
{

namespace
{
std::uint64_t ImageKey(std::uint64_t element, int ix, int iy)
{
  // Images within +-32767 periods (the validator bounds offsets far tighter).
  return (element << 32) | (static_cast<std::uint64_t>(ix + 32768) & 0xffff) << 16 |
    (static_cast<std::uint64_t>(iy + 32768) & 0xffff);
}

template <typename A>
vtkSmartPointer<A> NewArray(const char* name, int components, vtkIdType tuples)
{
  auto a = vtkSmartPointer<A>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}
} // namespace

const char* PolyDataConventions()
{
  return "One cell per bubble: a triangle strip that covers it exactly (its boundary is the "
         "bubble's outline, counter-clockwise); curved films sampled along their circular "
         "arcs (at least their midpoints). Lengths and areas in the network's units; Pressure in "
         "units of the film tension gamma per length, so that p_i - p_j = 2 gamma k across a film "
         "of curvature k, which bulges into the cell of lower pressure (Laplace-Young as Kelager "
         "and Erleben write it); ExcessPressure = Pressure - the atmosphere's (free) or - the "
         "mean (periodic); Area is the exact area of the arcs, TargetArea the area the bubble "
         "must have; Sides counts its junctions; BubbleId follows a bubble through time; "
         "Boundary is 1 for bubbles touching the atmosphere. The exact network is in the other "
         "Foam* field arrays.";
}

int ArcSegments(double theta, double chord, const PolyDataOptions& options)
{
  const double maxAngle = options.MaxSampleAngle > 0.0 ? options.MaxSampleAngle : Pi / 36.0;
  const double maxDeviation =
    options.MaxSampleDeviation > 0.0 ? options.MaxSampleDeviation : 1e-4;
  const double t = std::abs(theta);
  if (t < 1e-12)
  {
    return 1; // straight to rounding: its segment is below 1e-13 of the chord squared
  }
  // n pieces: each turns by 2t/n and strays r (1 - cos(t/n)) = 2 r sin^2(t/2n) from its chord.
  const double r = chord / (2.0 * std::sin(t));
  double n = std::ceil(2.0 * t / maxAngle - 1e-12);
  const double halfLimit = 2.0 * std::asin(std::min(1.0, std::sqrt(maxDeviation / (2.0 * r))));
  if (halfLimit > 0.0)
  {
    n = std::max(n, std::ceil(t / halfLimit - 1e-12));
  }
  // A curved film keeps its midpoint (an even number of pieces): with the two junctions it fixes
  // the arc, so angles measured from the samples need not be off by theta / n.
  n = std::min(std::max(n, 2.0), 100000.0);
  return static_cast<int>(n) + static_cast<int>(n) % 2;
}

vtkSmartPointer<vtkPolyData> MeshToPolyData(const Mesh& m, const PolyDataOptions& options)
{
  const bool periodic = m.IsPeriodic();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::vector<unsigned char> junctionFlag;
  auto addPoint = [&](Vec2 p, bool junction) {
    junctionFlag.push_back(junction ? 1 : 0);
    return points->InsertNextPoint(p.x, p.y, 0.0);
  };
  std::unordered_map<std::uint64_t, vtkIdType> junctionPoint; // periodic: (junction, image)
  std::unordered_map<std::uint64_t, vtkIdType> samplePoint;   // (film, image of its start)
  if (!periodic)
  {
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      addPoint(m.junctions[v].pos, true);
    }
  }
  auto segments = [&](double theta, double chord) { return ArcSegments(theta, chord, options); };

  const Index nc = m.NumberOfCells();
  vtkNew<vtkCellArray> strips;
  auto bubbleId = NewArray<vtkTypeInt64Array>("BubbleId", 1, nc);
  auto sides = NewArray<vtkIntArray>("Sides", 1, nc);
  auto area = NewArray<vtkDoubleArray>("Area", 1, nc);
  auto target = NewArray<vtkDoubleArray>("TargetArea", 1, nc);
  auto pressure = NewArray<vtkDoubleArray>("Pressure", 1, nc);
  auto excess = NewArray<vtkDoubleArray>("ExcessPressure", 1, nc);
  // Pressures matter by their differences: from the atmosphere (free) or from the mean (periodic).
  double reference = 0.0;
  if (m.ghost != None)
  {
    reference = m.cells[m.ghost].pressure;
  }
  else if (nc > 0)
  {
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      reference += m.IsGhost(f) ? 0.0 : m.cells[f].pressure;
    }
    reference /= nc;
  }
  auto perimeter = NewArray<vtkDoubleArray>("Perimeter", 1, nc);
  auto onBoundary = NewArray<vtkUnsignedCharArray>("Boundary", 1, nc);

  std::vector<Index> cycle;
  std::vector<Vec2> pos;
  std::vector<std::array<int, 2>> image;
  std::vector<vtkIdType> ids, strip;
  std::vector<Vec2> outline;
  std::vector<std::array<int, 3>> triangles;
  vtkIdType cellOut = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    // The cycle from its smallest half-edge, so the output does not depend on stored starts.
    cycle.clear();
    const Index start = m.CanonicalHalfEdge(f);
    Index h = start;
    do
    {
      cycle.push_back(h);
      h = m.Next(h);
    } while (h != start);
    const std::size_t n = cycle.size();
    pos.resize(n + 1);
    image.assign(n + 1, { 0, 0 });
    pos[0] = m.junctions[m.Origin(cycle[0])].pos;
    for (std::size_t k = 0; k < n; ++k)
    {
      pos[k + 1] = pos[k] + m.Chord(cycle[k]);
    }
    if (periodic)
    {
      Vec2 mean{ 0.0, 0.0 };
      for (std::size_t k = 0; k < n; ++k)
      {
        mean = mean + pos[k];
      }
      mean = (1.0 / n) * mean;
      const Vec2 shift{ std::floor(mean.x / m.lx) * m.lx, std::floor(mean.y / m.ly) * m.ly };
      for (std::size_t k = 0; k <= n; ++k)
      {
        pos[k] = pos[k] - shift;
        const Index v = k < n ? m.Origin(cycle[k]) : m.Origin(cycle[0]);
        const Vec2 d = pos[k] - m.junctions[v].pos;
        image[k] = { static_cast<int>(std::lround(d.x / m.lx)),
          static_cast<int>(std::lround(d.y / m.ly)) };
      }
    }
    ids.clear();
    for (std::size_t k = 0; k < n; ++k)
    {
      const Index he = cycle[k];
      const Index v = m.Origin(he);
      if (periodic)
      {
        const std::uint64_t key = ImageKey(static_cast<std::uint64_t>(v), image[k][0], image[k][1]);
        auto it = junctionPoint.find(key);
        if (it == junctionPoint.end())
        {
          it = junctionPoint.emplace(key, addPoint(pos[k], true)).first;
        }
        ids.push_back(it->second);
      }
      else
      {
        ids.push_back(v);
      }
      const double theta = m.Bulge(he);
      // From the film's own half-edge, so that both cells count the same samples.
      const Vec2 chordVector = m.Chord(2 * Mesh::FilmOf(he));
      const int segs = segments(theta, std::hypot(chordVector.x, chordVector.y));
      if (segs > 1)
      {
        const Index e = Mesh::FilmOf(he);
        const bool forward = (he & 1) == 0;
        // Samples are laid along the film's own direction (half-edge 2e), from its start.
        const std::size_t s = forward ? k : k + 1;
        const std::uint64_t key = ImageKey(static_cast<std::uint64_t>(e), image[s][0], image[s][1]);
        auto it = samplePoint.find(key);
        if (it == samplePoint.end())
        {
          const Vec2 a = forward ? pos[k] : pos[k + 1];
          const Vec2 b = a + m.Chord(2 * e);
          vtkIdType first = -1;
          for (int i = 1; i < segs; ++i)
          {
            const vtkIdType id = addPoint(ArcPoint(a, b, m.bulges[e], double(i) / segs), false);
            if (i == 1)
            {
              first = id;
            }
          }
          it = samplePoint.emplace(key, first).first;
        }
        for (int i = 1; i < segs; ++i)
        {
          ids.push_back(forward ? it->second + (i - 1) : it->second + (segs - 1 - i));
        }
      }
    }
    // The bubble as one triangle strip over its outline's points: drawn and integrated exactly
    // by any VTK reader (a polygon is filled as a fan from its first point, wrong where a film
    // bulges in); the outline is the strip's boundary (CellOutline).
    outline.resize(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k)
    {
      double x[3];
      points->GetPoint(ids[k], x);
      outline[k] = { x[0], x[1] };
    }
    TriangulatePolygon(outline, triangles); // a cell that touches itself keeps the fan
    strip.clear();
    for (int k : TriangleStrip(triangles))
    {
      strip.push_back(ids[static_cast<std::size_t>(k)]);
    }
    strips->InsertNextCell(static_cast<vtkIdType>(strip.size()), strip.data());
    const Cell& c = m.cells[f];
    bubbleId->SetValue(cellOut, c.id);
    sides->SetValue(cellOut, static_cast<int>(n));
    area->SetValue(cellOut, CellArea(m, f));
    target->SetValue(cellOut, c.targetArea);
    pressure->SetValue(cellOut, c.pressure);
    excess->SetValue(cellOut, c.pressure - reference);
    perimeter->SetValue(cellOut, CellPerimeter(m, f));
    bool onGhost = false;
    for (Index he : cycle)
    {
      onGhost = onGhost || m.IsGhost(m.Face(Mesh::Twin(he)));
    }
    onBoundary->SetValue(cellOut, onGhost ? 1 : 0);
    ++cellOut;
  }

  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetStrips(strips);
  auto junction = NewArray<vtkUnsignedCharArray>("Junction", 1, points->GetNumberOfPoints());
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    junction->SetValue(i, junctionFlag[i]);
  }
  pd->GetPointData()->AddArray(junction);
  pd->GetCellData()->AddArray(bubbleId);
  pd->GetCellData()->AddArray(sides);
  pd->GetCellData()->AddArray(area);
  pd->GetCellData()->AddArray(target);
  pd->GetCellData()->AddArray(pressure);
  pd->GetCellData()->AddArray(excess);
  pd->GetCellData()->AddArray(perimeter);
  pd->GetCellData()->AddArray(onBoundary);
  // What ParaView colours by on opening, and the ids that follow a bubble through time.
  pd->GetCellData()->SetActiveScalars("ExcessPressure");
  pd->GetCellData()->SetGlobalIds(bubbleId);

  // The exact network.
  vtkFieldData* fd = pd->GetFieldData();
  auto version = NewArray<vtkIntArray>("FoamFormatVersion", 1, 1);
  version->SetValue(0, PolyDataFormatVersion);
  auto boundary = NewArray<vtkIntArray>("FoamBoundary", 1, 1);
  boundary->SetValue(0, periodic ? 1 : 0);
  auto period = NewArray<vtkDoubleArray>("FoamPeriod", 2, 1);
  period->SetTypedTuple(0, std::array<double, 2>{ m.lx, m.ly }.data());
  auto ghostPressure = NewArray<vtkDoubleArray>("FoamGhostPressure", 1, 1);
  ghostPressure->SetValue(0, m.ghost == None ? 0.0 : m.cells[m.ghost].pressure);
  auto nextId = NewArray<vtkTypeInt64Array>("FoamNextBubbleId", 1, 1);
  nextId->SetValue(0, m.nextId);
  const Index nv = m.NumberOfJunctions();
  const Index ne = m.NumberOfFilms();
  auto jpos = NewArray<vtkDoubleArray>("FoamJunctionPosition", 2, nv);
  for (Index v = 0; v < nv; ++v)
  {
    jpos->SetTypedTuple(v, std::array<double, 2>{ m.junctions[v].pos.x, m.junctions[v].pos.y }.data());
  }
  auto fj = NewArray<vtkIntArray>("FoamFilmJunctions", 2, ne);
  auto fc = NewArray<vtkIntArray>("FoamFilmCells", 2, ne);
  auto fo = NewArray<vtkIntArray>("FoamFilmOffset", 2, ne);
  auto fb = NewArray<vtkDoubleArray>("FoamFilmBulge", 1, ne);
  for (Index e = 0; e < ne; ++e)
  {
    const HalfEdge& a = m.halfEdges[2 * e];
    const HalfEdge& b = m.halfEdges[2 * e + 1];
    fj->SetTypedTuple(e, std::array<int, 2>{ a.origin, b.origin }.data());
    fc->SetTypedTuple(e, std::array<int, 2>{ a.face, b.face }.data());
    fo->SetTypedTuple(e, std::array<int, 2>{ a.ox, a.oy }.data());
    fb->SetValue(e, m.bulges[e]);
  }
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{ version, boundary, period,
         ghostPressure, nextId, jpos, fj, fc, fo, fb })
  {
    fd->AddArray(a);
  }
  // What the arrays mean, where a ParaView user looks (the Information panel's field data).
  vtkNew<vtkStringArray> conventions;
  conventions->SetName("FoamConventions");
  conventions->InsertNextValue(PolyDataConventions());
  fd->AddArray(conventions);
  return pd;
}

namespace
{
/** A small open-addressing table of a strip's edges (a 10^5-cell frame has some 10^7 edges). */
struct EdgeTable
{
  struct Slot
  {
    vtkIdType a = -1, b = -1; ///< the edge as first seen (a -> b); a = -1: empty
    int uses = 0;
  };
  std::vector<Slot> slots;
  std::size_t mask = 0;
  void Reset(std::size_t edges)
  {
    std::size_t size = 16;
    while (size < 2 * edges)
    {
      size *= 2;
    }
    slots.assign(size, Slot());
    mask = size - 1;
  }
  Slot& Find(vtkIdType a, vtkIdType b)
  {
    const std::uint64_t lo = static_cast<std::uint64_t>(std::min(a, b));
    const std::uint64_t hi = static_cast<std::uint64_t>(std::max(a, b));
    std::size_t h = static_cast<std::size_t>((lo * 0x9E3779B97F4A7C15ull) ^ (hi * 0xC2B2AE3D27D4EB4Full));
    for (;; ++h)
    {
      Slot& slot = slots[(h ^ (h >> 29)) & mask];
      if (slot.a < 0 || (std::min(slot.a, slot.b) == std::min(a, b) && std::max(slot.a, slot.b) == std::max(a, b)))
      {
        return slot;
      }
    }
  }
};

bool StripOutline(const vtkIdType* s, vtkIdType n, std::vector<vtkIdType>& outline, std::string* error)
{
  outline.clear();
  thread_local EdgeTable edges;
  edges.Reset(3 * static_cast<std::size_t>(std::max<vtkIdType>(n, 0)));
  bool any = false;
  for (vtkIdType i = 0; i + 2 < n; ++i)
  {
    vtkIdType a = s[i], b = s[i + 1];
    const vtkIdType c = s[i + 2];
    if (a == b || b == c || a == c)
    {
      continue; // degenerate: joins two runs of the strip
    }
    if (i % 2 == 1)
    {
      std::swap(a, b);
    }
    any = true;
    for (const auto& [p, q] : { std::make_pair(a, b), std::make_pair(b, c), std::make_pair(c, a) })
    {
      EdgeTable::Slot& slot = edges.Find(p, q);
      if (slot.a < 0)
      {
        slot.a = p;
        slot.b = q;
      }
      if (++slot.uses > 2)
      {
        return Fail(error, Cat("the edge between points ", std::min(p, q), " and ", std::max(p, q),
          " is in more than two of its triangles"));
      }
    }
  }
  if (!any)
  {
    return Fail(error, "it has no triangle of three distinct points");
  }
  // The boundary: the edges of one triangle, as that triangle goes.
  using Edge = std::array<vtkIdType, 2>;
  thread_local std::vector<Edge> boundary;
  boundary.clear();
  for (const EdgeTable::Slot& slot : edges.slots)
  {
    if (slot.a >= 0 && slot.uses == 1)
    {
      boundary.push_back({ slot.a, slot.b });
    }
  }
  if (boundary.empty())
  {
    return Fail(error, "its triangles have no boundary");
  }
  std::sort(boundary.begin(), boundary.end());
  for (std::size_t k = 1; k < boundary.size(); ++k)
  {
    if (boundary[k][0] == boundary[k - 1][0])
    {
      return Fail(error, Cat("its boundary passes point ", boundary[k][0], " twice"));
    }
  }
  auto next = [&](vtkIdType p) -> vtkIdType {
    const auto it = std::lower_bound(boundary.begin(), boundary.end(), Edge{ p, 0 },
      [](const Edge& x, const Edge& y) { return x[0] < y[0]; });
    return it != boundary.end() && (*it)[0] == p ? (*it)[1] : -1;
  };
  vtkIdType p = boundary.front()[0];
  do
  {
    outline.push_back(p);
    p = next(p);
    if (p < 0 || outline.size() > boundary.size())
    {
      return Fail(error, "its boundary is not one closed loop (triangles of both orientations?)");
    }
  } while (p != outline.front());
  if (outline.size() != boundary.size())
  {
    return Fail(error, Cat("its boundary is ", boundary.size(), " edges of which one loop has ",
      outline.size(), " (a hole, or two pieces)"));
  }
  return true;
}
} // namespace

bool CellOutline(vtkPolyData* data, vtkIdType cell, std::vector<vtkIdType>& outline, std::string* error)
{
  outline.clear();
  if (!data || cell < 0 || cell >= data->GetNumberOfCells())
  {
    return Fail(error, Cat("there is no cell ", cell));
  }
  vtkNew<vtkIdList> list;
  const int type = data->GetCellType(cell);
  data->GetCellPoints(cell, list);
  const vtkIdType n = list->GetNumberOfIds();
  const vtkIdType* pts = list->GetPointer(0);
  if (type == VTK_TRIANGLE_STRIP)
  {
    std::string why;
    return StripOutline(pts, n, outline, &why) || Fail(error, Cat("triangle strip ", cell, ": ", why));
  }
  if (type != VTK_POLYGON && type != VTK_TRIANGLE && type != VTK_QUAD)
  {
    return Fail(error, Cat("cell ", cell, " is neither a polygon nor a triangle strip"));
  }
  outline.assign(pts, pts + n);
  return true;
}

vtkSmartPointer<vtkPolyData> StripsAsPolygons(vtkPolyData* data, std::string* error)
{
  if (!data)
  {
    Fail(error, "no input");
    return nullptr;
  }
  vtkSmartPointer<vtkPolyData> in = data;
  if (data->GetNumberOfStrips() == 0)
  {
    return in;
  }
  const vtkIdType np = data->GetNumberOfPoints();
  vtkNew<vtkCellArray> polys;
  polys->DeepCopy(data->GetPolys());
  vtkCellArray* strips = data->GetStrips();
  vtkNew<vtkIdList> ids;
  std::vector<vtkIdType> outline;
  std::string why;
  const vtkIdType first = data->GetNumberOfVerts() + data->GetNumberOfLines() + data->GetNumberOfPolys();
  for (vtkIdType c = 0; c < strips->GetNumberOfCells(); ++c)
  {
    strips->GetCellAtId(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      if (ids->GetId(k) < 0 || ids->GetId(k) >= np)
      {
        Fail(error, Cat("triangle strip ", first + c, " refers to point ", ids->GetId(k),
          ", which does not exist"));
        return nullptr;
      }
    }
    if (!StripOutline(ids->GetPointer(0), ids->GetNumberOfIds(), outline, &why))
    {
      Fail(error, Cat("triangle strip ", first + c, ": ", why));
      return nullptr;
    }
    polys->InsertNextCell(static_cast<vtkIdType>(outline.size()), outline.data());
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(data->GetPoints());
  out->SetVerts(data->GetVerts());
  out->SetLines(data->GetLines());
  out->SetPolys(polys);
  // Cells are numbered vertices, lines, polygons, strips: the outlines follow the polygons.
  out->GetPointData()->ShallowCopy(data->GetPointData());
  out->GetCellData()->ShallowCopy(data->GetCellData());
  out->GetFieldData()->ShallowCopy(data->GetFieldData());
  return out;
}

bool HasFoamNetwork(vtkPolyData* data)
{
  return data && data->GetFieldData() && data->GetFieldData()->GetAbstractArray("FoamFormatVersion");
}

namespace
{
/** A field or attribute array of the given type, components and tuples, or an error. */
template <typename A>
A* GetArray(vtkFieldData* fd, const char* name, int components, vtkIdType tuples,
  std::string* error)
{
  vtkAbstractArray* raw = fd ? fd->GetAbstractArray(name) : nullptr;
  if (!raw)
  {
    Fail(error, Cat("the file has no array ", name));
    return nullptr;
  }
  A* a = A::SafeDownCast(raw);
  if (!a)
  {
    Fail(error, Cat("array ", name, " has the wrong type (", raw->GetClassName(), ")"));
    return nullptr;
  }
  if (a->GetNumberOfComponents() != components)
  {
    Fail(error, Cat("array ", name, " has ", a->GetNumberOfComponents(),
      " components (expected ", components, ")"));
    return nullptr;
  }
  if (tuples >= 0 && a->GetNumberOfTuples() != tuples)
  {
    Fail(error, Cat("array ", name, " has ", a->GetNumberOfTuples(), " values (expected ", tuples,
      ")"));
    return nullptr;
  }
  return a;
}

/** Any numeric array read as doubles, with finiteness checked. */
vtkDataArray* GetNumbers(vtkFieldData* fd, const char* name, int components, vtkIdType tuples,
  std::string* error)
{
  vtkDataArray* a = GetArray<vtkDataArray>(fd, name, components, tuples, error);
  if (!a)
  {
    return nullptr;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      if (!std::isfinite(a->GetComponent(i, c)))
      {
        Fail(error, Cat("array ", name, " has a non-finite value at index ", i));
        return nullptr;
      }
    }
  }
  return a;
}

bool IntegerValued(vtkDataArray* a, const char* name, std::string* error, double limit = 2e9)
{
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      const double v = a->GetComponent(i, c);
      if (v != std::floor(v) || std::abs(v) > limit)
      {
        return Fail(error, Cat("array ", name, " has a non-integer value at index ", i));
      }
    }
  }
  return true;
}

bool ExactPolyDataToMesh(vtkPolyData* pd, Mesh& out, std::string* error)
{
  vtkFieldData* fd = pd->GetFieldData();
  vtkDataArray* version = GetNumbers(fd, "FoamFormatVersion", 1, 1, error);
  if (!version)
  {
    return false;
  }
  if (version->GetComponent(0, 0) != PolyDataFormatVersion)
  {
    return Fail(error, Cat("unsupported FoamFormatVersion ", version->GetComponent(0, 0),
      " (this program reads version ", PolyDataFormatVersion, ")"));
  }
  vtkDataArray* boundary = GetNumbers(fd, "FoamBoundary", 1, 1, error);
  vtkDataArray* period = boundary ? GetNumbers(fd, "FoamPeriod", 2, 1, error) : nullptr;
  vtkDataArray* ghostP = period ? GetNumbers(fd, "FoamGhostPressure", 1, 1, error) : nullptr;
  vtkDataArray* nextId = ghostP ? GetNumbers(fd, "FoamNextBubbleId", 1, 1, error) : nullptr;
  vtkDataArray* jpos = nextId ? GetNumbers(fd, "FoamJunctionPosition", 2, -1, error) : nullptr;
  vtkDataArray* fj = jpos ? GetNumbers(fd, "FoamFilmJunctions", 2, -1, error) : nullptr;
  if (!fj)
  {
    return false;
  }
  const vtkIdType ne = fj->GetNumberOfTuples();
  vtkDataArray* fc = GetNumbers(fd, "FoamFilmCells", 2, ne, error);
  vtkDataArray* fo = fc ? GetNumbers(fd, "FoamFilmOffset", 2, ne, error) : nullptr;
  vtkDataArray* fb = fo ? GetNumbers(fd, "FoamFilmBulge", 1, ne, error) : nullptr;
  if (!fb)
  {
    return false;
  }
  const int b = static_cast<int>(boundary->GetComponent(0, 0));
  if (boundary->GetComponent(0, 0) != 0.0 && boundary->GetComponent(0, 0) != 1.0)
  {
    return Fail(error, Cat("FoamBoundary must be 0 (free) or 1 (periodic), not ",
      boundary->GetComponent(0, 0)));
  }
  if (!IntegerValued(fj, "FoamFilmJunctions", error) || !IntegerValued(fc, "FoamFilmCells", error) ||
    !IntegerValued(fo, "FoamFilmOffset", error) || !IntegerValued(nextId, "FoamNextBubbleId", error, 9007199254740992.0))
  {
    return false;
  }
  const vtkIdType nc = pd->GetNumberOfPolys();
  if (pd->GetNumberOfCells() != nc)
  {
    return Fail(error, Cat("the file has ", pd->GetNumberOfCells() - nc,
      " cells that are not polygons"));
  }
  vtkCellData* cd = pd->GetCellData();
  vtkDataArray* ids = GetNumbers(cd, "BubbleId", 1, nc, error);
  vtkDataArray* pressure = ids ? GetNumbers(cd, "Pressure", 1, nc, error) : nullptr;
  vtkDataArray* target = pressure ? GetNumbers(cd, "TargetArea", 1, nc, error) : nullptr;
  if (!target || !IntegerValued(ids, "BubbleId", error, 9007199254740992.0))
  {
    return false;
  }
  vtkDataArray* junctionFlag = GetNumbers(pd->GetPointData(), "Junction", 1,
    pd->GetNumberOfPoints(), error);
  if (!junctionFlag)
  {
    return false;
  }

  Mesh m;
  m.boundary = b == 1 ? Boundary::Periodic : Boundary::Free;
  m.lx = period->GetComponent(0, 0);
  m.ly = period->GetComponent(0, 1);
  m.nextId = static_cast<std::int64_t>(nextId->GetComponent(0, 0));
  const vtkIdType nv = jpos->GetNumberOfTuples();
  const vtkIdType nfaces = nc + (m.boundary == Boundary::Free ? 1 : 0);
  if (2 * ne != 3 * nv)
  {
    return Fail(error, Cat("the file has ", nv, " junctions and ", ne,
      " films: not a trivalent network (2E = 3V fails)"));
  }
  m.junctions.resize(nv);
  for (vtkIdType v = 0; v < nv; ++v)
  {
    m.junctions[v].pos = { jpos->GetComponent(v, 0), jpos->GetComponent(v, 1) };
  }
  m.halfEdges.resize(2 * ne);
  m.bulges.resize(ne);
  for (vtkIdType e = 0; e < ne; ++e)
  {
    for (int s = 0; s < 2; ++s)
    {
      const double o = fj->GetComponent(e, s);
      const double f = fc->GetComponent(e, s);
      if (o < 0 || o >= nv)
      {
        return Fail(error, Cat("film ", e, " refers to junction ", o, ", which does not exist"));
      }
      if (f < 0 || f >= nfaces)
      {
        return Fail(error, Cat("film ", e, " refers to cell ", f, ", which does not exist"));
      }
      HalfEdge& h = m.halfEdges[2 * e + s];
      h.origin = static_cast<Index>(o);
      h.face = static_cast<Index>(f);
      const int sign = s == 0 ? 1 : -1;
      h.ox = sign * static_cast<int>(fo->GetComponent(e, 0));
      h.oy = sign * static_cast<int>(fo->GetComponent(e, 1));
    }
    m.bulges[e] = fb->GetComponent(e, 0);
  }
  m.cells.resize(nfaces);
  for (vtkIdType c = 0; c < nc; ++c)
  {
    m.cells[c].id = static_cast<std::int64_t>(ids->GetComponent(c, 0));
    m.cells[c].pressure = pressure->GetComponent(c, 0);
    m.cells[c].targetArea = target->GetComponent(c, 0);
  }
  if (m.boundary == Boundary::Free)
  {
    m.ghost = static_cast<Index>(nc);
    m.cells[nc].pressure = ghostP->GetComponent(0, 0);
    m.cells[nc].targetArea = 0.0;
    m.cells[nc].id = -1;
  }
  // Links: next(h) is the half-edge of the same cell that leaves the end of h.
  std::vector<std::array<Index, 3>> outgoing(nv, { None, None, None });
  std::vector<int> degree(nv, 0);
  for (Index h = 0; h < 2 * ne; ++h)
  {
    const Index v = m.halfEdges[h].origin;
    if (degree[v] >= 3)
    {
      return Fail(error, Cat("junction ", v, " joins more than 3 films: not trivalent"));
    }
    outgoing[v][degree[v]++] = h;
  }
  for (Index v = 0; v < nv; ++v)
  {
    if (degree[v] != 3)
    {
      return Fail(error, Cat("junction ", v, " joins ", degree[v], " films: not trivalent"));
    }
  }
  for (Index h = 0; h < 2 * ne; ++h)
  {
    const Index end = m.halfEdges[Mesh::Twin(h)].origin;
    Index next = None;
    for (Index c : outgoing[end])
    {
      if (m.halfEdges[c].face == m.halfEdges[h].face)
      {
        if (next != None)
        {
          return Fail(error, Cat("cell ", m.halfEdges[h].face, " passes junction ", end,
            " twice: it touches itself"));
        }
        next = c;
      }
    }
    if (next == None)
    {
      return Fail(error, Cat("film ", h / 2, ": its cell ", m.halfEdges[h].face,
        " does not continue at junction ", end));
    }
    m.halfEdges[h].next = next;
    m.halfEdges[next].prev = h;
  }
  for (Index h = 0; h < 2 * ne; ++h)
  {
    Cell& c = m.cells[m.halfEdges[h].face];
    if (c.halfEdge == None)
    {
      c.halfEdge = h;
    }
    if (m.junctions[m.halfEdges[h].origin].halfEdge == None)
    {
      m.junctions[m.halfEdges[h].origin].halfEdge = h;
    }
  }
  for (vtkIdType f = 0; f < nfaces; ++f)
  {
    if (m.cells[f].halfEdge == None)
    {
      return Fail(error, Cat("cell ", f, " has no films"));
    }
  }
  const ValidationReport report = Validate(m);
  if (!report.Ok())
  {
    return Fail(error, "the network in the file is invalid: " + report.Summary());
  }
  // The polygons must show this network: as many junction points as sides, at its junctions.
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> pts;
  double bounds[6];
  pd->GetPoints()->GetBounds(bounds);
  const double scale = std::max({ 1.0, std::abs(bounds[0]), std::abs(bounds[1]),
    std::abs(bounds[2]), std::abs(bounds[3]) });
  for (vtkIdType c = 0; c < nc; ++c)
  {
    polys->GetCellAtId(c, pts);
    std::vector<Vec2> corners;
    for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
    {
      const vtkIdType p = pts->GetId(k);
      if (p < 0 || p >= pd->GetNumberOfPoints())
      {
        return Fail(error, Cat("polygon ", c, " refers to point ", p, ", which does not exist"));
      }
      if (junctionFlag->GetComponent(p, 0) != 0.0)
      {
        double x[3];
        pd->GetPoint(p, x);
        corners.push_back({ x[0], x[1] });
      }
    }
    const std::vector<Vec2> expected = FacePolygon(m, static_cast<Index>(c));
    if (corners.size() != expected.size())
    {
      return Fail(error, Cat("polygon ", c, " has ", corners.size(),
        " junction points but the stored network gives its cell ", expected.size(),
        " sides (the file was edited?)"));
    }
    // Same cyclic sequence up to a rotation and a lattice shift.
    bool matched = false;
    for (std::size_t r = 0; r < corners.size() && !matched; ++r)
    {
      const Vec2 shift = corners[r] - expected[0];
      if (m.IsPeriodic())
      {
        const double sx = std::round(shift.x / m.lx) * m.lx, sy = std::round(shift.y / m.ly) * m.ly;
        if (std::abs(shift.x - sx) > 1e-9 * scale || std::abs(shift.y - sy) > 1e-9 * scale)
        {
          continue;
        }
      }
      else if (std::abs(shift.x) > 1e-9 * scale || std::abs(shift.y) > 1e-9 * scale)
      {
        continue;
      }
      matched = true;
      for (std::size_t k = 0; k < corners.size() && matched; ++k)
      {
        const Vec2 d = corners[(r + k) % corners.size()] - expected[k] - shift;
        matched = std::abs(d.x) <= 1e-9 * scale && std::abs(d.y) <= 1e-9 * scale;
      }
    }
    if (!matched)
    {
      return Fail(error, Cat("polygon ", c,
        " does not match the network stored in the file's field data (the file was edited?)"));
    }
  }
  out = std::move(m);
  return true;
}
} // namespace

bool CheckPlanarPoints(vtkPolyData* data, std::string* error)
{
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    double x[3];
    data->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      return Fail(error, Cat("point ", i, " has a non-finite coordinate"));
    }
  }
  double bounds[6];
  data->GetBounds(bounds);
  if (bounds[5] - bounds[4] > 1e-9 * std::max(bounds[1] - bounds[0], bounds[3] - bounds[2]))
  {
    return Fail(error, "the polygons are not in the z = 0 plane (a 2D network is expected)");
  }
  return true;
}

namespace
{
/** The points of plain polygons as vertices of a network: each point its own vertex (free), or
 *  the copies of a point in a periodic tessellation one vertex with lattice images. */
struct PeriodicCopies
{
  double lx = 0.0, ly = 0.0;                ///< the period; 0 when free
  std::vector<Index> vertex;                ///< per point: its vertex
  std::vector<std::array<int, 2>> image;    ///< per point: its lattice image of the vertex
  std::vector<Vec2> vertexPosition;         ///< per vertex (inside the period when periodic)
  std::vector<vtkIdType> pointOf;           ///< per vertex: one of its points
};

/** Points within tol (max norm) of a position, in a hash grid of cells 8 tol wide. */
class PointGrid
{
public:
  PointGrid(vtkPolyData* pd, double tol)
    : Data(pd)
    , Tol(tol)
    , Cell(8.0 * tol)
  {
    double b[6];
    pd->GetBounds(b);
    this->X0 = b[0];
    this->Y0 = b[2];
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      double x[3];
      pd->GetPoint(p, x);
      this->Cells[this->Key(this->Index(x[0], this->X0), this->Index(x[1], this->Y0))].push_back(p);
    }
  }
  /** The nearest point within the tolerance of (x, y), or -1. */
  vtkIdType Find(double x, double y) const
  {
    const long long ix = this->Index(x, this->X0), iy = this->Index(y, this->Y0);
    vtkIdType found = -1;
    double nearest = this->Tol + 1.0;
    for (long long i = ix - 1; i <= ix + 1; ++i)
    {
      for (long long j = iy - 1; j <= iy + 1; ++j)
      {
        auto it = this->Cells.find(this->Key(i, j));
        if (it == this->Cells.end())
        {
          continue;
        }
        for (vtkIdType p : it->second)
        {
          double q[3];
          this->Data->GetPoint(p, q);
          const double d = std::max(std::abs(q[0] - x), std::abs(q[1] - y));
          if (d <= this->Tol && d < nearest)
          {
            nearest = d;
            found = p;
          }
        }
      }
    }
    return found;
  }

private:
  long long Index(double v, double v0) const
  {
    const double c = std::floor((v - v0) / this->Cell);
    return static_cast<long long>(std::max(-4e18, std::min(4e18, c)));
  }
  static std::uint64_t Key(long long i, long long j)
  {
    return static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j);
  }
  vtkPolyData* Data;
  double Tol, Cell, X0 = 0.0, Y0 = 0.0;
  std::unordered_map<std::uint64_t, std::vector<vtkIdType>> Cells;
};

/**
 * Finds whether counter-clockwise polygons `poly` over the points of pd are a periodic
 * tessellation written unwrapped: every boundary edge (used by one polygon) has a copy, reversed,
 * one period (lx, 0), (0, ly) or (lx, ly) away. The period is `given` (both positive), or else
 * the most frequent axis-parallel translation between reversed boundary edges. `boundary`
 * forces a free result (Free), or a periodic one (Periodic: refused when not found). Copies
 * of one point become one vertex. A tessellation that is periodic for more than half of its
 * boundary edges but not for all is refused, like a given period that does not fit.
 */
bool FindPeriodicCopies(vtkPolyData* pd, const std::vector<std::vector<vtkIdType>>& poly,
  const double given[2], PlainBoundary boundary, double tol, PeriodicCopies& out,
  std::string* error)
{
  const vtkIdType np = pd->GetNumberOfPoints();
  const auto X = [&](vtkIdType p) {
    double x[3];
    pd->GetPoint(p, x);
    return Vec2{ x[0], x[1] };
  };
  out = PeriodicCopies{};
  out.vertex.resize(np);
  out.image.assign(np, { 0, 0 });
  out.vertexPosition.resize(np);
  out.pointOf.resize(np);
  for (vtkIdType p = 0; p < np; ++p)
  {
    out.vertex[p] = static_cast<Index>(p);
    out.vertexPosition[p] = X(p);
    out.pointOf[p] = p;
  }
  if (boundary == PlainBoundary::Free)
  {
    return true;
  }
  const auto key = [&](vtkIdType a, vtkIdType b) {
    return static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(np) +
      static_cast<std::uint64_t>(b);
  };
  std::unordered_set<std::uint64_t> directed;
  for (const auto& p : poly)
  {
    for (std::size_t k = 0; k < p.size(); ++k)
    {
      directed.insert(key(p[k], p[(k + 1) % p.size()]));
    }
  }
  std::vector<std::array<vtkIdType, 2>> edges; // boundary edges, directed as their polygon
  for (const auto& p : poly)
  {
    for (std::size_t k = 0; k < p.size(); ++k)
    {
      const vtkIdType a = p[k], b = p[(k + 1) % p.size()];
      if (!directed.count(key(b, a)))
      {
        edges.push_back({ a, b });
      }
    }
  }
  const bool isBoundary = !edges.empty();
  double lx = given[0], ly = given[1];
  const bool haveGiven = lx > 0.0 && ly > 0.0;
  if (!haveGiven && isBoundary)
  {
    // Votes: translations T with (a + T, b + T) a reversed boundary edge, along x or along y.
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> byDirection;
    const double cell = 8.0 * tol;
    const auto dkey = [&](long long i, long long j) {
      return static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j);
    };
    const auto q = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
    for (std::size_t e = 0; e < edges.size(); ++e)
    {
      const Vec2 d = X(edges[e][1]) - X(edges[e][0]);
      byDirection[dkey(q(d.x), q(d.y))].push_back(e);
    }
    std::map<long long, std::pair<int, double>> votes[2];
    for (const auto& e : edges)
    {
      const Vec2 xa = X(e[0]), xb = X(e[1]), d = xb - xa;
      std::size_t scanned = 0;
      for (long long i = q(-d.x) - 1; i <= q(-d.x) + 1; ++i)
      {
        for (long long j = q(-d.y) - 1; j <= q(-d.y) + 1; ++j)
        {
          auto it = byDirection.find(dkey(i, j));
          if (it == byDirection.end())
          {
            continue;
          }
          for (std::size_t f : it->second)
          {
            if (++scanned > 4096)
            {
              break;
            }
            const Vec2 xc = X(edges[f][0]), xd = X(edges[f][1]);
            const Vec2 r = (xd - xc) + d;
            if (std::abs(r.x) > tol || std::abs(r.y) > tol)
            {
              continue;
            }
            const Vec2 t = xc - xb;
            for (int axis = 0; axis < 2; ++axis)
            {
              const double along = axis == 0 ? t.x : t.y, across = axis == 0 ? t.y : t.x;
              if (std::abs(across) <= tol && std::abs(along) > 1e3 * tol)
              {
                auto& v = votes[axis][std::llround(std::abs(along) / cell)];
                ++v.first;
                v.second = std::abs(along);
              }
            }
          }
        }
      }
    }
    double best[2] = { 0.0, 0.0 };
    for (int axis = 0; axis < 2; ++axis)
    {
      int count = 0;
      for (const auto& v : votes[axis])
      {
        if (v.second.first > count)
        {
          count = v.second.first;
          best[axis] = v.second.second;
        }
      }
    }
    lx = best[0];
    ly = best[1];
  }
  const bool found = isBoundary && lx > 0.0 && ly > 0.0;
  if (!found)
  {
    if (boundary == PlainBoundary::Periodic || haveGiven)
    {
      return Fail(error, "the polygons are not a periodic tessellation written unwrapped (no "
        "boundary edge repeats one period away along x and along y)");
    }
    return true;
  }
  // Pair every boundary edge with its copy one period away.
  const PointGrid grid(pd, tol);
  std::vector<vtkIdType> parent(np);
  for (vtkIdType p = 0; p < np; ++p)
  {
    parent[p] = p;
  }
  const auto root = [&](vtkIdType p) {
    while (parent[p] != p)
    {
      parent[p] = parent[parent[p]];
      p = parent[p];
    }
    return p;
  };
  const Vec2 shifts[8] = { { lx, 0.0 }, { -lx, 0.0 }, { 0.0, ly }, { 0.0, -ly }, { lx, ly },
    { lx, -ly }, { -lx, ly }, { -lx, -ly } };
  std::size_t paired = 0;
  for (const auto& e : edges)
  {
    const Vec2 xa = X(e[0]), xb = X(e[1]);
    for (const Vec2& t : shifts)
    {
      const vtkIdType c = grid.Find(xb.x + t.x, xb.y + t.y);
      const vtkIdType d = grid.Find(xa.x + t.x, xa.y + t.y);
      if (c >= 0 && d >= 0 && directed.count(key(c, d)) && !directed.count(key(d, c)))
      {
        parent[root(e[0])] = root(d);
        parent[root(e[1])] = root(c);
        ++paired;
        break;
      }
    }
  }
  if (paired < edges.size())
  {
    const std::string what = Cat("a periodic tessellation of period ", lx, " x ", ly, " (",
      paired, " of ", edges.size(), " boundary edges repeat one period away, ",
      edges.size() - paired, " do not)");
    if (haveGiven)
    {
      return Fail(error, "field arrays FoamBoundary and FoamPeriod declare " + what);
    }
    if (boundary == PlainBoundary::Periodic || 2 * paired > edges.size())
    {
      return Fail(error, "the polygons look like " + what +
        ": not a complete periodic tessellation, and not a free cluster either");
    }
    return true;
  }
  // One vertex per class of copies, inside the period; each point an image of it.
  std::vector<Index> vertexOfRoot(np, None);
  out.vertexPosition.clear();
  out.pointOf.clear();
  for (vtkIdType p = 0; p < np; ++p)
  {
    const vtkIdType r = root(p);
    if (vertexOfRoot[r] == None)
    {
      vertexOfRoot[r] = static_cast<Index>(out.vertexPosition.size());
      Vec2 x = X(r);
      x.x -= std::floor(x.x / lx) * lx;
      x.y -= std::floor(x.y / ly) * ly;
      x.x = x.x >= lx ? 0.0 : x.x;
      x.y = x.y >= ly ? 0.0 : x.y;
      out.vertexPosition.push_back(x);
      out.pointOf.push_back(r);
    }
    const Index v = vertexOfRoot[r];
    out.vertex[p] = v;
    const Vec2 d = X(p) - out.vertexPosition[v];
    const double ix = std::round(d.x / lx), iy = std::round(d.y / ly);
    if (std::abs(d.x - ix * lx) > 1e3 * tol || std::abs(d.y - iy * ly) > 1e3 * tol ||
      std::abs(ix) > 1000 || std::abs(iy) > 1000)
    {
      return Fail(error, Cat("point ", p, " is a periodic copy of point ", r,
        " but not a whole number of periods away from it"));
    }
    out.image[p] = { static_cast<int>(ix), static_cast<int>(iy) };
  }
  out.lx = lx;
  out.ly = ly;
  return true;
}
/** The network of CCW polygons `poly` over the points of pd (input: the file's own poly data,
 *  for its arrays), their points made vertices by wrap. */
bool BuildPlainNetwork(vtkPolyData* input, vtkPolyData* pd,
  const std::vector<std::vector<vtkIdType>>& poly, const PeriodicCopies& wrap,
  double ghostPressure, Mesh& out, std::string* error)
{
  const vtkIdType nc = static_cast<vtkIdType>(poly.size());
  auto where = [&](vtkIdType p) {
    double x[3];
    pd->GetPoint(p, x);
    return Cat("point ", p, " at (", x[0], ", ", x[1], ")");
  };
  const bool periodic = wrap.lx > 0.0;
  const Index nv = static_cast<Index>(wrap.vertexPosition.size());
  const auto vertexOf = [&](vtkIdType p) { return wrap.vertex[p]; };
  const auto imageOf = [&](vtkIdType p) { return wrap.image[p]; };
  // An edge of the network: from vertex a to vertex b, b in the lattice image (dx, dy) from a's.
  struct EdgeKey
  {
    Index a, b;
    int dx, dy;
    bool operator==(const EdgeKey& o) const
    {
      return a == o.a && b == o.b && dx == o.dx && dy == o.dy;
    }
  };
  struct EdgeHash
  {
    std::size_t operator()(const EdgeKey& k) const
    {
      return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(k.a) * 0x9E3779B97F4A7C15ull ^
        (static_cast<std::uint64_t>(k.b) << 20) ^ ImageKey(0, k.dx, k.dy));
    }
  };
  const auto edge = [&](vtkIdType p, vtkIdType q) {
    const std::array<int, 2> ip = imageOf(p), iq = imageOf(q);
    return EdgeKey{ vertexOf(p), vertexOf(q), iq[0] - ip[0], iq[1] - ip[1] };
  };
  // Directed edges: each used once; each undirected edge by at most two polygons.
  std::unordered_map<EdgeKey, vtkIdType, EdgeHash> directed;
  std::vector<int> degree(nv, 0);
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const auto& p = poly[c];
    for (std::size_t k = 0; k < p.size(); ++k)
    {
      const vtkIdType a = p[k], b = p[(k + 1) % p.size()];
      const EdgeKey e = edge(a, b);
      auto ins = directed.emplace(e, c);
      if (!ins.second)
      {
        return Fail(error, Cat("polygons ", ins.first->second, " and ", c,
          " overlap along the edge from ", where(a), " to point ", b));
      }
      if (directed.find(EdgeKey{ e.b, e.a, -e.dx, -e.dy }) == directed.end())
      {
        ++degree[e.a];
        ++degree[e.b];
      }
    }
  }
  // Junctions: three films; two-valent points are merged away.
  vtkDataArray* flag = pd->GetPointData()->GetArray("Junction");
  std::vector<Index> junctionIndex(nv, None);
  MeshBuilder builder(periodic ? Boundary::Periodic : Boundary::Free, wrap.lx, wrap.ly);
  for (Index v = 0; v < nv; ++v)
  {
    const int deg = degree[v];
    const vtkIdType p = wrap.pointOf[v];
    if (deg == 0)
    {
      continue; // not used by any polygon
    }
    const bool marked = flag ? flag->GetComponent(p, 0) != 0.0 : deg == 3;
    if (deg > 3 || deg < 2)
    {
      return Fail(error, Cat(where(p), " joins ", deg,
        " edges: not a trivalent network (every junction joins exactly three films)"));
    }
    if (marked != (deg == 3))
    {
      return Fail(error, Cat(where(p), " joins ", deg, " edges but is ",
        marked ? "" : "not ", "marked as a junction"));
    }
    if (deg == 3)
    {
      junctionIndex[v] = builder.AddJunction(wrap.vertexPosition[v]);
    }
  }
  const auto junctionOf = [&](vtkIdType p) { return junctionIndex[vertexOf(p)]; };
  // Films: the runs of edges between junctions along each polygon.
  std::unordered_map<EdgeKey, Index, EdgeHash> expectTwin; // first edge of the reverse run -> film
  std::vector<Index> cycle;
  std::vector<Vec2> run;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const auto& p = poly[c];
    const std::size_t n = p.size();
    std::size_t first = n;
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (junctionOf(p[k]) != None)
      {
        first = first == n ? k : first;
        ++count;
      }
    }
    if (count < 2 && !(periodic && count == 1))
    {
      return Fail(error, Cat("polygon ", c, " has ", count,
        " junction(s): a cell must meet its neighbours at two or more junctions"));
    }
    cycle.clear();
    std::size_t k = first;
    do
    {
      std::size_t m = (k + 1) % n;
      run.clear();
      double x[3];
      pd->GetPoint(p[k], x);
      run.push_back({ x[0], x[1] });
      while (junctionOf(p[m]) == None)
      {
        pd->GetPoint(p[m], x);
        run.push_back({ x[0], x[1] });
        m = (m + 1) % n;
      }
      pd->GetPoint(p[m], x);
      run.push_back({ x[0], x[1] });
      const vtkIdType before = p[(m + n - 1) % n];
      auto it = expectTwin.find(edge(p[k], p[(k + 1) % n]));
      if (it != expectTwin.end())
      {
        cycle.push_back(2 * it->second + 1);
        expectTwin.erase(it);
      }
      else
      {
        const Vec2 chord = run.back() - run.front();
        const double L = std::hypot(chord.x, chord.y);
        double bulge = 0.0;
        if (run.size() > 2)
        {
          const double s = PolygonArea(run);
          if (std::abs(s) > 1e-12 * L * L)
          {
            bulge = BulgeForSegmentArea(s, L);
          }
        }
        const std::array<int, 2> ia = imageOf(p[k]), ib = imageOf(p[m]);
        const Index film = builder.AddFilm(junctionOf(p[k]), junctionOf(p[m]), ib[0] - ia[0],
          ib[1] - ia[1], bulge);
        cycle.push_back(2 * film);
        expectTwin.emplace(edge(p[m], before), film);
      }
      k = m;
    } while (k != first);
    builder.AddCell(cycle, 1.0, ghostPressure, static_cast<std::int64_t>(c));
  }
  builder.SetGhostPressure(ghostPressure);
  Mesh m;
  std::string why;
  if (!builder.Build(m, &why))
  {
    return Fail(error, "not a cellular network: " + why);
  }
  const Index bad = SetTargetAreasToAreas(m);
  if (bad != None)
  {
    return Fail(error, Cat("polygon ", bad, " gives a cell of non-positive area ",
      CellArea(m, bad)));
  }
  // A TargetArea cell array (one value per polygon) gives the targets; else they are the areas.
  if (vtkDataArray* t = input->GetCellData()->GetArray("TargetArea"))
  {
    if (t->GetNumberOfComponents() != 1 || t->GetNumberOfTuples() != input->GetNumberOfPolys())
    {
      return Fail(error, "cell array TargetArea does not have one value per polygon");
    }
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (m.IsGhost(f))
      {
        continue;
      }
      const std::int64_t id = m.cells[f].id;
      const double a = (id >= 0 && id < t->GetNumberOfTuples()) ? t->GetComponent(id, 0) : NAN;
      if (!std::isfinite(a) || a <= 0.0)
      {
        return Fail(error, Cat("cell array TargetArea: polygon ", id, " has target ", a,
          " (a positive area is needed)"));
      }
      m.cells[f].targetArea = a;
    }
  }
  out = std::move(m);
  return true;
}
} // namespace

bool PlainPolyDataToMesh(vtkPolyData* data, double ghostPressure, Mesh& out, std::string* error,
  const PlainImport& how)
{
  const vtkSmartPointer<vtkPolyData> input = StripsAsPolygons(data, error);
  if (data && !input)
  {
    return false;
  }
  if (!input || input->GetNumberOfPolys() == 0)
  {
    return Fail(error, "the input has no polygons");
  }
  if (input->GetNumberOfCells() != input->GetNumberOfPolys())
  {
    return Fail(error, Cat("the input has ", input->GetNumberOfCells() - input->GetNumberOfPolys(),
      " cells that are not polygons or triangle strips (vertices or lines): a cell network is "
      "polygons only"));
  }
  {
    const vtkIdType np0 = input->GetNumberOfPoints();
    vtkNew<vtkIdList> ids0;
    for (vtkIdType c = 0; c < input->GetNumberOfPolys(); ++c)
    {
      input->GetPolys()->GetCellAtId(c, ids0);
      for (vtkIdType k = 0; k < ids0->GetNumberOfIds(); ++k)
      {
        if (ids0->GetId(k) < 0 || ids0->GetId(k) >= np0)
        {
          return Fail(error, Cat("polygon ", c, " refers to point ", ids0->GetId(k),
            ", which does not exist"));
        }
      }
    }
  }
  if (!CheckPlanarPoints(input, error))
  {
    return false;
  }
  double bounds[6];
  input->GetBounds(bounds);
  // Merge coincident points (tessellations often repeat the shared corners per tile).
  const double diag = std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2]);
  vtkNew<vtkPolyData> polysOnly;
  polysOnly->SetPoints(input->GetPoints());
  polysOnly->SetPolys(input->GetPolys());
  if (vtkDataArray* j = input->GetPointData()->GetArray("Junction"))
  {
    if (j->GetNumberOfTuples() != input->GetNumberOfPoints() || j->GetNumberOfComponents() != 1)
    {
      return Fail(error, "point array Junction does not have one value per point");
    }
    polysOnly->GetPointData()->AddArray(j);
  }
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputData(polysOnly);
  clean->PointMergingOn();
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(1e-12 * diag);
  clean->ConvertPolysToLinesOff();
  clean->ConvertLinesToPointsOff();
  clean->ConvertStripsToPolysOff();
  clean->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  clean->Update();
  vtkPolyData* pd = clean->GetOutput();
  const vtkIdType nc = pd->GetNumberOfPolys();
  if (nc != input->GetNumberOfPolys())
  {
    return Fail(error, Cat(input->GetNumberOfPolys() - nc,
      " polygon(s) are degenerate (fewer than three distinct points)"));
  }
  auto where = [&](vtkIdType p) {
    double x[3];
    pd->GetPoint(p, x);
    return Cat("point ", p, " at (", x[0], ", ", x[1], ")");
  };
  // Polygons, counter-clockwise.
  std::vector<std::vector<vtkIdType>> poly(nc);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    pd->GetPolys()->GetCellAtId(c, ids);
    auto& p = poly[c];
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      const vtkIdType id = ids->GetId(k);
      if (p.empty() || p.back() != id)
      {
        p.push_back(id);
      }
    }
    while (p.size() > 1 && p.front() == p.back())
    {
      p.pop_back();
    }
    if (p.size() < 3)
    {
      return Fail(error, Cat("polygon ", c, " has fewer than three distinct points"));
    }
    std::unordered_set<vtkIdType> distinct(p.begin(), p.end());
    if (distinct.size() != p.size())
    {
      return Fail(error, Cat("polygon ", c, " passes through ", where(p[0]),
        " or another point twice (it touches itself)"));
    }
    std::vector<Vec2> xy;
    for (vtkIdType id : p)
    {
      double x[3];
      pd->GetPoint(id, x);
      xy.push_back({ x[0], x[1] });
    }
    const double a = PolygonArea(xy);
    if (!(std::abs(a) > 0.0))
    {
      return Fail(error, Cat("polygon ", c, " has zero area"));
    }
    if (a < 0.0)
    {
      std::reverse(p.begin(), p.end());
    }
  }
  // A periodic tessellation written unwrapped (each cell once, in one piece): its boundary edges
  // repeat one period away. The period comes from FoamBoundary/FoamPeriod field arrays if given,
  // else it is found; the copies of a point then become one junction with lattice images.
  PeriodicCopies wrap;
  double given[2] = { 0.0, 0.0 };
  double tol = 1e-9 * diag;
  {
    vtkFieldData* fd = input->GetFieldData();
    vtkDataArray* b = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray("FoamBoundary")) : nullptr;
    vtkDataArray* per = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray("FoamPeriod")) : nullptr;
    if (b && per && b->GetNumberOfTuples() == 1 && per->GetNumberOfTuples() == 1 &&
      per->GetNumberOfComponents() == 2 && b->GetComponent(0, 0) == 1.0)
    {
      given[0] = per->GetComponent(0, 0);
      given[1] = per->GetComponent(0, 1);
      if (!(given[0] > 0.0) || !(given[1] > 0.0) || !std::isfinite(given[0]) ||
        !std::isfinite(given[1]))
      {
        return Fail(error, Cat("field array FoamPeriod must be two positive periods (got ",
          given[0], " x ", given[1], ")"));
      }
    }
    PlainBoundary kind = how.boundary;
    if (kind == PlainBoundary::Auto && b && b->GetNumberOfTuples() == 1 &&
      b->GetComponent(0, 0) == 0.0)
    {
      kind = PlainBoundary::Free; // declared free
    }
    // Copies agree to rounding: of doubles, or of the floats many programs write.
    if (input->GetPoints()->GetDataType() == VTK_FLOAT)
    {
      const double size = std::max({ diag, std::abs(bounds[0]), std::abs(bounds[1]),
        std::abs(bounds[2]), std::abs(bounds[3]) });
      tol = std::max(tol, 8.0 * std::numeric_limits<float>::epsilon() * size);
    }
    if (!FindPeriodicCopies(pd, poly, given, kind, tol, wrap, error))
    {
      return false;
    }
  }
  if (BuildPlainNetwork(input, pd, poly, wrap, ghostPressure, out, error))
  {
    return true;
  }
  if (how.boundary != PlainBoundary::Auto || given[0] > 0.0 || !(wrap.lx > 0.0))
  {
    return false;
  }
  // Found periodic, but not a valid torus that way (a lone square repeats too): a cluster.
  PeriodicCopies identity;
  FindPeriodicCopies(pd, poly, given, PlainBoundary::Free, tol, identity, nullptr);
  return BuildPlainNetwork(input, pd, poly, identity, ghostPressure, out, error);
}

bool PolyDataToMesh(vtkPolyData* data, Mesh& out, std::string* error)
{
  if (!data)
  {
    return Fail(error, "no input");
  }
  if (HasFoamNetwork(data))
  {
    const vtkSmartPointer<vtkPolyData> polygons = StripsAsPolygons(data, error);
    return polygons && ExactPolyDataToMesh(polygons, out, error);
  }
  return PlainPolyDataToMesh(data, 1.0, out, error);
}

} // namespace foam
