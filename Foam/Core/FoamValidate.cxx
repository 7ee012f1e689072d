#include "FoamValidate.h"

#include "FoamGeometry.h"
#include "FoamText.h"

#include <cmath>
#include <unordered_set>

namespace foam
{

std::string Problem::ToString() const
{
  return Cat(this->element, ": ", this->message, " [", this->rule, "]");
}

std::string ValidationReport::Summary() const
{
  if (this->Ok())
  {
    return "valid";
  }
  std::string s = this->problems.front().ToString();
  if (this->count > 1)
  {
    s += Cat(" (and ", this->count - 1, " more problem", this->count > 2 ? "s" : "", ")");
  }
  return s;
}

namespace
{
class Checker
{
public:
  Checker(const Mesh& m, std::size_t maxProblems, bool geometry)
    : M(m)
    , Max(maxProblems)
    , Geometry(geometry)
  {
  }

  template <typename... T>
  void Add(const char* rule, const std::string& element, const T&... what)
  {
    ++this->Report.count;
    if (this->Report.problems.size() < this->Max)
    {
      this->Report.problems.push_back({ rule, element, Cat(what...) });
    }
  }

  std::string CellName(Index f) const
  {
    if (f == this->M.ghost)
    {
      return Cat("cell ", f, " (the ghost)");
    }
    return Cat("cell ", f, " (id ", this->M.cells[f].id, ")");
  }

  ValidationReport Run();

private:
  bool CheckRanges();
  void CheckLinks();
  void CheckCycles();
  void CheckJunctions();
  void CheckBoundary();
  void CheckEuler();
  void CheckConnected();
  void CheckData();
  void CheckGeometry();

  const Mesh& M;
  std::size_t Max;
  bool Geometry;
  ValidationReport Report;
};

bool Checker::CheckRanges()
{
  const Mesh& m = this->M;
  const std::size_t before = this->Report.count;
  if (m.halfEdges.size() != 2 * m.bulges.size())
  {
    this->Add("sizes", "network", "there are ", m.halfEdges.size(), " half-edges for ",
      m.bulges.size(), " films (expected two per film)");
    return false;
  }
  const Index nv = m.NumberOfJunctions();
  const Index nh = m.NumberOfHalfEdges();
  const Index nf = m.NumberOfFaces();
  for (Index h = 0; h < nh; ++h)
  {
    const HalfEdge& e = m.halfEdges[h];
    if (e.origin < 0 || e.origin >= nv || e.face < 0 || e.face >= nf || e.next < 0 ||
      e.next >= nh || e.prev < 0 || e.prev >= nh)
    {
      this->Add("range", Cat("half-edge ", h), "refers to an element that does not exist (origin ",
        e.origin, ", face ", e.face, ", next ", e.next, ", prev ", e.prev, ")");
    }
  }
  for (Index v = 0; v < nv; ++v)
  {
    const Index h = m.junctions[v].halfEdge;
    if (h < 0 || h >= nh)
    {
      this->Add("range", Cat("junction ", v), "its half-edge ", h, " does not exist");
    }
  }
  for (Index f = 0; f < nf; ++f)
  {
    const Index h = m.cells[f].halfEdge;
    if (h < 0 || h >= nh)
    {
      this->Add("range", this->CellName(f), "its half-edge ", h, " does not exist");
    }
  }
  if (m.ghost != None && (m.ghost < 0 || m.ghost >= nf))
  {
    this->Add("range", "network", "the ghost index ", m.ghost, " is not a face");
  }
  return this->Report.count == before;
}

void Checker::CheckLinks()
{
  const Mesh& m = this->M;
  for (Index h = 0; h < m.NumberOfHalfEdges(); ++h)
  {
    const Index t = Mesh::Twin(h);
    const Index n = m.Next(h);
    if (m.Origin(t) != m.Origin(n))
    {
      this->Add("twin", Cat("half-edge ", h), "ends at junction ", m.Origin(t),
        " (where its twin starts) but the next half-edge of its cell starts at junction ",
        m.Origin(n));
    }
    if (m.Origin(h) == m.Origin(t) && m.halfEdges[h].ox == 0 && m.halfEdges[h].oy == 0)
    {
      if ((h & 1) == 0)
      {
        this->Add("loop", Cat("film ", Mesh::FilmOf(h)), "starts and ends at junction ",
          m.Origin(h));
      }
    }
    if (m.Face(h) == m.Face(t) && (h & 1) == 0)
    {
      this->Add("self-contact", Cat("film ", Mesh::FilmOf(h)), this->CellName(m.Face(h)),
        " is on both of its sides (a face touching itself along a film)");
    }
    if (m.Prev(n) != h)
    {
      this->Add("links", Cat("half-edge ", h), "next is ", n, " but prev of ", n, " is ",
        m.Prev(n));
    }
    if (m.Next(m.Prev(h)) != h)
    {
      this->Add("links", Cat("half-edge ", h), "prev is ", m.Prev(h), " but next of that is ",
        m.Next(m.Prev(h)));
    }
    if (m.Face(n) != m.Face(h))
    {
      this->Add("cycle", Cat("half-edge ", h), "belongs to ", this->CellName(m.Face(h)),
        " but its next half-edge ", n, " belongs to ", this->CellName(m.Face(n)));
    }
  }
}

void Checker::CheckCycles()
{
  const Mesh& m = this->M;
  const Index nh = m.NumberOfHalfEdges();
  std::vector<char> seen(nh, 0);
  std::size_t total = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    const Index start = m.cells[f].halfEdge;
    if (m.Face(start) != f)
    {
      this->Add("cycle", this->CellName(f), "its half-edge ", start, " belongs to ",
        this->CellName(m.Face(start)));
      continue;
    }
    Index h = start;
    Index steps = 0;
    bool closed = false;
    do
    {
      if (seen[h])
      {
        break;
      }
      seen[h] = 1;
      ++steps;
      ++total;
      h = m.Next(h);
      if (h == start)
      {
        closed = true;
      }
    } while (!closed && steps <= nh);
    if (!closed)
    {
      this->Add("cycle", this->CellName(f), "its boundary does not close (following next from ",
        "half-edge ", start, " does not come back)");
    }
    else if (steps < 2 && f != m.ghost)
    {
      this->Add("cycle", this->CellName(f), "has ", steps, " side (a cell needs at least two)");
    }
  }
  if (total != static_cast<std::size_t>(nh))
  {
    for (Index h = 0; h < nh; ++h)
    {
      if (!seen[h])
      {
        this->Add("cycle", Cat("half-edge ", h), "is not on the boundary cycle of its ",
          this->CellName(m.Face(h)));
        break;
      }
    }
  }
}

void Checker::CheckJunctions()
{
  const Mesh& m = this->M;
  const Index nv = m.NumberOfJunctions();
  std::vector<int> degree(nv, 0);
  for (Index h = 0; h < m.NumberOfHalfEdges(); ++h)
  {
    ++degree[m.Origin(h)];
  }
  for (Index v = 0; v < nv; ++v)
  {
    if (degree[v] != 3)
    {
      this->Add("trivalence", Cat("junction ", v), "joins ", degree[v], " films (must be 3)");
      continue;
    }
    const Index start = m.junctions[v].halfEdge;
    if (m.Origin(start) != v)
    {
      this->Add("trivalence", Cat("junction ", v), "its half-edge ", start,
        " does not start there");
      continue;
    }
    Index h = start;
    int around = 0;
    do
    {
      ++around;
      h = m.NextAround(h);
    } while (h != start && around <= 3 && m.Origin(h) == v);
    if (around != 3 || h != start)
    {
      this->Add("trivalence", Cat("junction ", v),
        "its three films do not form one fan (the cells around it are not linked in order)");
    }
  }
}

void Checker::CheckBoundary()
{
  const Mesh& m = this->M;
  if (m.boundary == Boundary::Free)
  {
    if (m.ghost == None)
    {
      this->Add("ghost", "network", "a free network needs a ghost face (the outside)");
      return;
    }
    if (m.lx != 0.0 || m.ly != 0.0)
    {
      this->Add("period", "network", "a free network has no period (got ", m.lx, " x ", m.ly, ")");
    }
    if (m.ghost != m.NumberOfFaces() - 1)
    {
      this->Add("ghost", "network", "the ghost is face ", m.ghost, " but must be the last face (",
        m.NumberOfFaces() - 1, ")");
    }
    for (Index h = 0; h < m.NumberOfHalfEdges(); ++h)
    {
      if (m.halfEdges[h].ox != 0 || m.halfEdges[h].oy != 0)
      {
        this->Add("offset", Cat("half-edge ", h), "has a lattice offset in a free network");
      }
    }
    std::unordered_set<Index> onGhost;
    Index h = m.cells[m.ghost].halfEdge;
    const Index start = h;
    Index steps = 0;
    do
    {
      if (!onGhost.insert(m.Origin(h)).second)
      {
        this->Add("ghost", Cat("junction ", m.Origin(h)),
          "the ghost touches it twice (the cluster is pinched there)");
      }
      h = m.Next(h);
      ++steps;
    } while (h != start && steps <= m.NumberOfHalfEdges());
    return;
  }
  // Periodic.
  if (m.ghost != None)
  {
    this->Add("ghost", "network", "a periodic network has no ghost, but face ", m.ghost,
      " is marked as one");
  }
  if (!(m.lx > 0.0) || !(m.ly > 0.0) || !std::isfinite(m.lx) || !std::isfinite(m.ly))
  {
    this->Add("period", "network", "the periods must be positive and finite (", m.lx, " x ", m.ly,
      ")");
    return;
  }
  for (Index h = 0; h < m.NumberOfHalfEdges(); h += 2)
  {
    const HalfEdge& a = m.halfEdges[h];
    const HalfEdge& b = m.halfEdges[h + 1];
    if (std::abs(a.ox) > 4 || std::abs(a.oy) > 4)
    {
      this->Add("offset", Cat("film ", h / 2), "has the lattice offset (", a.ox, ",", a.oy,
        "): a film may not span more than a few periods");
    }
    if (a.ox != -b.ox || a.oy != -b.oy)
    {
      this->Add("offset", Cat("film ", h / 2), "its two half-edges have offsets (", a.ox, ",", a.oy,
        ") and (", b.ox, ",", b.oy, "), which are not opposite");
    }
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    long long sx = 0, sy = 0;
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    Index steps = 0;
    do
    {
      sx += m.halfEdges[h].ox;
      sy += m.halfEdges[h].oy;
      h = m.Next(h);
      ++steps;
    } while (h != start && steps <= m.NumberOfHalfEdges());
    if (sx != 0 || sy != 0)
    {
      this->Add("offset", this->CellName(f), "its lattice offsets add up to (", sx, ",", sy,
        "), not zero: the cell wraps around the torus");
    }
  }
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    const Vec2 p = m.junctions[v].pos;
    if (std::isfinite(p.x) && std::isfinite(p.y) &&
      (p.x < 0.0 || p.x >= m.lx || p.y < 0.0 || p.y >= m.ly))
    {
      this->Add("period", Cat("junction ", v), "lies at (", p.x, ", ", p.y,
        "), outside the periodic rectangle");
    }
  }
}

void Checker::CheckEuler()
{
  const Mesh& m = this->M;
  const long long v = m.NumberOfJunctions();
  const long long e = m.NumberOfFilms();
  const long long f = m.NumberOfCells();
  if (2 * e != 3 * v)
  {
    this->Add("euler", "network", "2E = ", 2 * e, " but 3V = ", 3 * v, " (trivalence)");
  }
  if (m.boundary == Boundary::Free)
  {
    if (v != 2 * (f - 1) || e != 3 * (f - 1))
    {
      this->Add("euler", "network", "V = ", v, ", E = ", e, ", F = ", f,
        "; a free cluster needs V = 2(F-1) and E = 3(F-1)");
    }
    long long sum = 0;
    for (Index c = 0; c < m.NumberOfFaces(); ++c)
    {
      if (!m.IsGhost(c))
      {
        sum += 6 - m.Sides(c);
      }
    }
    const long long ng = m.ghost == None ? 0 : m.Sides(m.ghost);
    if (sum != 6 + ng)
    {
      this->Add("euler", "network", "sum of (6 - n) over the cells is ", sum,
        " but must be 6 + n_ghost = ", 6 + ng);
    }
  }
  else
  {
    if (v - e + f != 0)
    {
      this->Add("euler", "network", "V - E + F = ", v - e + f, " (V = ", v, ", E = ", e, ", F = ",
        f, "); a periodic network needs 0");
    }
  }
}

void Checker::CheckConnected()
{
  const Mesh& m = this->M;
  const Index nf = m.NumberOfFaces();
  if (nf == 0)
  {
    this->Add("connected", "network", "has no cells");
    return;
  }
  std::vector<char> seen(nf, 0);
  std::vector<Index> stack{ 0 };
  seen[0] = 1;
  Index reached = 1;
  while (!stack.empty())
  {
    const Index f = stack.back();
    stack.pop_back();
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    Index steps = 0;
    do
    {
      const Index g = m.Face(Mesh::Twin(h));
      if (!seen[g])
      {
        seen[g] = 1;
        ++reached;
        stack.push_back(g);
      }
      h = m.Next(h);
      ++steps;
    } while (h != start && steps <= m.NumberOfHalfEdges());
  }
  if (reached != nf)
  {
    for (Index f = 0; f < nf; ++f)
    {
      if (!seen[f])
      {
        this->Add("connected", this->CellName(f), "cannot be reached from cell 0 ",
          "(the network is in several pieces)");
        break;
      }
    }
  }
}

void Checker::CheckGeometry()
{
  // Counter-clockwise cells of positive area that cover the cluster once (free: the ghost's
  // signed area is minus the cluster's) or the periodic rectangle once; films of non-zero length.
  const Mesh& m = this->M;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    if (c.x == 0.0 && c.y == 0.0)
    {
      this->Add("length", Cat("film ", e), "has zero length (its junctions coincide)");
    }
  }
  double total = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const double a = CellArea(m, f);
    if (!(a > 0.0))
    {
      this->Add("area", this->CellName(f), "has area ", a,
        " (cells are counter-clockwise, of positive area)");
    }
    const double turning = CellTurning(m, f);
    if (std::abs(turning - 2.0 * Pi) >= Pi)
    {
      this->Add("winding", this->CellName(f), "its boundary turns by ", turning,
        " rad instead of 2 pi: it loops");
    }
    total += a;
  }
  if (!(total > 0.0))
  {
    return;
  }
  if (m.boundary == Boundary::Free)
  {
    const double outside = CellArea(m, m.ghost);
    if (std::abs(total + outside) > 1e-9 * total)
    {
      this->Add("area", this->CellName(m.ghost), "encloses ", -outside,
        " but the cells cover ", total, " (cells overlap or are turned inside out)");
    }
  }
  else if (std::abs(total - m.lx * m.ly) > 1e-9 * m.lx * m.ly)
  {
    this->Add("area", "network", "the cells cover ", total, " but the periodic rectangle has ",
      m.lx * m.ly, " (a wrong lattice covering)");
  }
}

void Checker::CheckData()
{
  const Mesh& m = this->M;
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    const Vec2 p = m.junctions[v].pos;
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      this->Add("finite", Cat("junction ", v), "has a non-finite position (", p.x, ", ", p.y, ")");
    }
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const double t = m.bulges[e];
    if (!std::isfinite(t) || t <= -Pi || t >= Pi)
    {
      this->Add("bulge", Cat("film ", e), "has bulge ", t, " (must be finite, in (-pi, pi))");
    }
  }
  std::unordered_set<std::int64_t> ids;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    const Cell& c = m.cells[f];
    if (!std::isfinite(c.pressure))
    {
      this->Add("finite", this->CellName(f), "has a non-finite pressure ", c.pressure);
    }
    if (m.IsGhost(f))
    {
      continue;
    }
    if (!std::isfinite(c.targetArea) || !(c.targetArea > 0.0))
    {
      this->Add("area", this->CellName(f), "has target area ", c.targetArea,
        " (must be positive and finite)");
    }
    if (c.id < 0 || c.id >= m.nextId)
    {
      this->Add("id", this->CellName(f), "has an id outside [0, next id = ", m.nextId, ")");
    }
    else if (!ids.insert(c.id).second)
    {
      this->Add("id", this->CellName(f), "has the same id as another cell");
    }
  }
}

ValidationReport Checker::Run()
{
  if (!this->CheckRanges())
  {
    return this->Report; // links cannot be followed safely
  }
  const std::size_t c0 = this->Report.count;
  this->CheckLinks();
  const bool linksOk = this->Report.count == c0;
  this->CheckData();
  if (!linksOk)
  {
    // Cycle walks would only repeat the cause; the fan check is bounded and says more.
    this->CheckJunctions();
    return this->Report;
  }
  const std::size_t c1 = this->Report.count;
  this->CheckCycles();
  this->CheckJunctions();
  if (this->Report.count != c1)
  {
    return this->Report;
  }
  this->CheckBoundary();
  this->CheckEuler();
  this->CheckConnected();
  if (this->Geometry && this->Report.count == 0)
  {
    this->CheckGeometry(); // only meaningful on a sound network with finite data
  }
  return this->Report;
}
} // namespace

ValidationReport Validate(const Mesh& mesh, std::size_t maxProblems)
{
  return Checker(mesh, maxProblems, true).Run();
}

ValidationReport ValidateTopology(const Mesh& mesh, std::size_t maxProblems)
{
  return Checker(mesh, maxProblems, false).Run();
}

} // namespace foam
