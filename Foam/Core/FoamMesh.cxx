#include "FoamMesh.h"

#include "FoamText.h"
#include "FoamValidate.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace foam
{

const char* BoundaryName(Boundary b)
{
  return b == Boundary::Free ? "free" : "periodic";
}

int Mesh::Sides(Index f) const
{
  const Index start = this->cells[f].halfEdge;
  int n = 0;
  Index h = start;
  do
  {
    ++n;
    h = this->Next(h);
  } while (h != start);
  return n;
}

std::vector<Index> Mesh::FaceHalfEdges(Index f) const
{
  std::vector<Index> out;
  const Index start = this->cells[f].halfEdge;
  Index h = start;
  do
  {
    out.push_back(h);
    h = this->Next(h);
  } while (h != start);
  return out;
}

Index Mesh::CanonicalHalfEdge(Index f) const
{
  const Index start = this->cells[f].halfEdge;
  Index best = start;
  for (Index h = this->Next(start); h != start; h = this->Next(h))
  {
    best = std::min(best, h);
  }
  return best;
}

void Mesh::Scale(double s)
{
  for (auto& j : this->junctions)
  {
    j.pos = s * j.pos;
  }
  this->lx *= s;
  this->ly *= s;
  double reference = 0.0;
  if (this->ghost != None)
  {
    reference = this->cells[this->ghost].pressure;
  }
  else if (!this->cells.empty())
  {
    for (const Cell& c : this->cells)
    {
      reference += c.pressure;
    }
    reference /= static_cast<double>(this->cells.size());
  }
  for (Index f = 0; f < this->NumberOfFaces(); ++f)
  {
    Cell& c = this->cells[f];
    c.pressure = reference + (c.pressure - reference) / s;
    if (!this->IsGhost(f))
    {
      c.targetArea *= s * s;
    }
  }
  if (this->IsPeriodic())
  {
    for (Index v = 0; v < this->NumberOfJunctions(); ++v)
    {
      this->WrapJunction(v);
    }
  }
}

void Mesh::CanonicalizeStoredHalfEdges()
{
  for (Cell& c : this->cells)
  {
    c.halfEdge = None;
  }
  for (Junction& j : this->junctions)
  {
    j.halfEdge = None;
  }
  for (Index h = 0; h < this->NumberOfHalfEdges(); ++h)
  {
    Cell& c = this->cells[this->halfEdges[h].face];
    if (c.halfEdge == None)
    {
      c.halfEdge = h; // the smallest index of its cycle
    }
    Junction& j = this->junctions[this->halfEdges[h].origin];
    if (j.halfEdge == None)
    {
      j.halfEdge = h; // its smallest outgoing half-edge
    }
  }
}

void Mesh::WrapJunction(Index v)
{
  if (!this->IsPeriodic())
  {
    return;
  }
  Vec2& p = this->junctions[v].pos;
  const int sx = static_cast<int>(std::floor(p.x / this->lx));
  const int sy = static_cast<int>(std::floor(p.y / this->ly));
  if (sx == 0 && sy == 0)
  {
    return;
  }
  p.x -= sx * this->lx;
  p.y -= sy * this->ly;
  // Rounding can land exactly on the far edge.
  if (p.x >= this->lx)
  {
    p.x = 0.0;
  }
  if (p.y >= this->ly)
  {
    p.y = 0.0;
  }
  // The start moved back by (sx, sy) periods: the offsets of its films' ends shrink by as much.
  Index h = this->junctions[v].halfEdge;
  for (int k = 0; k < 3; ++k)
  {
    this->halfEdges[h].ox -= sx;
    this->halfEdges[h].oy -= sy;
    this->halfEdges[Twin(h)].ox += sx;
    this->halfEdges[Twin(h)].oy += sy;
    h = this->NextAround(h);
  }
}

namespace
{
template <typename T>
bool Differ(const char* what, std::size_t i, const T& a, const T& b, std::string* why)
{
  if (a == b)
  {
    return false;
  }
  if (why)
  {
    std::ostringstream s;
    s.precision(17);
    s << what << " " << i << " differs: " << a << " vs " << b;
    *why = s.str();
  }
  return true;
}
}

bool SameNetwork(const Mesh& a, const Mesh& b, std::string* why)
{
  if (Differ("boundary", 0, static_cast<int>(a.boundary), static_cast<int>(b.boundary), why) ||
    Differ("period x", 0, a.lx, b.lx, why) || Differ("period y", 0, a.ly, b.ly, why) ||
    Differ("ghost", 0, a.ghost, b.ghost, why) || Differ("next id", 0, a.nextId, b.nextId, why) ||
    Differ("junction count", 0, a.junctions.size(), b.junctions.size(), why) ||
    Differ("half-edge count", 0, a.halfEdges.size(), b.halfEdges.size(), why) ||
    Differ("film count", 0, a.bulges.size(), b.bulges.size(), why) ||
    Differ("face count", 0, a.cells.size(), b.cells.size(), why))
  {
    return false;
  }
  for (std::size_t i = 0; i < a.junctions.size(); ++i)
  {
    if (Differ("junction x", i, a.junctions[i].pos.x, b.junctions[i].pos.x, why) ||
      Differ("junction y", i, a.junctions[i].pos.y, b.junctions[i].pos.y, why))
    {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.halfEdges.size(); ++i)
  {
    const HalfEdge& p = a.halfEdges[i];
    const HalfEdge& q = b.halfEdges[i];
    if (Differ("half-edge origin", i, p.origin, q.origin, why) ||
      Differ("half-edge face", i, p.face, q.face, why) ||
      Differ("half-edge next", i, p.next, q.next, why) ||
      Differ("half-edge prev", i, p.prev, q.prev, why) ||
      Differ("half-edge offset x", i, p.ox, q.ox, why) ||
      Differ("half-edge offset y", i, p.oy, q.oy, why))
    {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.bulges.size(); ++i)
  {
    if (Differ("film bulge", i, a.bulges[i], b.bulges[i], why))
    {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.cells.size(); ++i)
  {
    if (Differ("cell pressure", i, a.cells[i].pressure, b.cells[i].pressure, why) ||
      Differ("cell id", i, a.cells[i].id, b.cells[i].id, why) ||
      (static_cast<Index>(i) != a.ghost &&
        Differ("cell target area", i, a.cells[i].targetArea, b.cells[i].targetArea, why)))
    {
      return false;
    }
  }
  return true;
}

MeshBuilder::MeshBuilder(Boundary boundary, double lx, double ly)
{
  this->M.boundary = boundary;
  this->M.lx = lx;
  this->M.ly = ly;
}

void MeshBuilder::Reserve(std::size_t junctions, std::size_t films, std::size_t cells)
{
  this->M.junctions.reserve(junctions);
  this->M.halfEdges.reserve(2 * films);
  this->M.bulges.reserve(films);
  this->M.cells.reserve(cells + 1);
  this->Cycles.reserve(cells);
}

Index MeshBuilder::AddJunction(Vec2 pos)
{
  this->M.junctions.push_back({ pos, None });
  return this->M.NumberOfJunctions() - 1;
}

Index MeshBuilder::AddFilm(Index a, Index b, int ox, int oy, double bulge)
{
  HalfEdge h0;
  h0.origin = a;
  h0.ox = ox;
  h0.oy = oy;
  HalfEdge h1;
  h1.origin = b;
  h1.ox = -ox;
  h1.oy = -oy;
  this->M.halfEdges.push_back(h0);
  this->M.halfEdges.push_back(h1);
  this->M.bulges.push_back(bulge);
  return this->M.NumberOfFilms() - 1;
}

Index MeshBuilder::AddCell(
  const std::vector<Index>& cycle, double targetArea, double pressure, std::int64_t id)
{
  Cell c;
  c.pressure = pressure;
  c.targetArea = targetArea;
  c.id = id;
  this->M.cells.push_back(c);
  this->Cycles.push_back(cycle);
  return this->M.NumberOfFaces() - 1;
}


bool MeshBuilder::Build(Mesh& out, std::string* error)
{
  Mesh& m = this->M;
  auto fail = [&](const std::string& msg) {
    if (error)
    {
      *error = msg;
    }
    return false;
  };
  const Index nh = m.NumberOfHalfEdges();
  const Index nv = m.NumberOfJunctions();
  for (Index h = 0; h < nh; ++h)
  {
    if (m.halfEdges[h].origin < 0 || m.halfEdges[h].origin >= nv)
    {
      return fail(Cat("film ", h / 2, " refers to a junction that does not exist"));
    }
  }
  // Cell cycles.
  for (Index f = 0; f < static_cast<Index>(this->Cycles.size()); ++f)
  {
    const auto& cyc = this->Cycles[f];
    if (cyc.empty())
    {
      return fail(Cat("cell ", f, " has no films"));
    }
    for (std::size_t k = 0; k < cyc.size(); ++k)
    {
      const Index h = cyc[k];
      const Index n = cyc[(k + 1) % cyc.size()];
      if (h < 0 || h >= nh || n < 0 || n >= nh)
      {
        return fail(Cat("cell ", f, " refers to a half-edge that does not exist"));
      }
      if (m.halfEdges[h].face != None)
      {
        return fail(Cat("half-edge ", h, " is used by two cells (", m.halfEdges[h].face, " and ", f, ")"));
      }
      if (m.Dest(h) != m.Origin(n))
      {
        return fail(Cat("cell ", f, ": its boundary is not a closed cycle at half-edge ", h));
      }
      m.halfEdges[h].face = f;
      m.halfEdges[h].next = n;
      m.halfEdges[n].prev = h;
    }
  }
  // Left-over half-edges: the ghost.
  std::vector<Index> left;
  for (Index h = 0; h < nh; ++h)
  {
    if (m.halfEdges[h].face == None)
    {
      left.push_back(h);
    }
  }
  if (m.boundary == Boundary::Periodic)
  {
    if (!left.empty())
    {
      return fail(Cat("periodic network: film ", left[0] / 2, " borders only one cell"));
    }
    m.ghost = None;
  }
  else
  {
    if (left.empty())
    {
      return fail("free network: no film borders the outside (ghost bubble)");
    }
    const Index g = m.NumberOfFaces();
    Cell ghostCell;
    ghostCell.pressure = this->GhostPressure;
    ghostCell.targetArea = 0.0;
    ghostCell.id = -1;
    m.cells.push_back(ghostCell);
    m.ghost = g;
    std::unordered_map<Index, Index> outOf; // junction -> left-over half-edge leaving it
    outOf.reserve(left.size() * 2);
    for (Index h : left)
    {
      if (!outOf.emplace(m.Origin(h), h).second)
      {
        const Vec2 p = m.junctions[m.Origin(h)].pos;
        return fail(Cat("junction ", m.Origin(h), " at (", p.x, ", ", p.y,
          ") touches the outside twice (the cluster is pinched there)"));
      }
    }
    for (Index h : left)
    {
      auto it = outOf.find(m.Dest(h));
      if (it == outOf.end())
      {
        return fail(Cat("the outline is not closed at junction ", m.Dest(h)));
      }
      m.halfEdges[h].face = g;
      m.halfEdges[h].next = it->second;
      m.halfEdges[it->second].prev = h;
    }
    // The ghost must be a single cycle.
    Index count = 0;
    Index h = left[0];
    do
    {
      ++count;
      h = m.halfEdges[h].next;
    } while (h != left[0] && count <= static_cast<Index>(left.size()));
    if (count != static_cast<Index>(left.size()))
    {
      return fail("the outline of the network is not one closed loop (a hole, or several "
                  "separate clusters)");
    }
  }
  m.CanonicalizeStoredHalfEdges();
  std::int64_t maxId = -1;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    maxId = std::max(maxId, m.cells[f].id);
  }
  m.nextId = this->NextId >= 0 ? this->NextId : maxId + 1;
  const ValidationReport report = Validate(m);
  if (!report.Ok())
  {
    return fail(report.Summary());
  }
  out = std::move(m);
  return true;
}

} // namespace foam
