// T1 flips: exact neighbour changes inside, on the boundary and across a periodic edge; the
// validator after thousands of random flips; the refusal rules.
#include "FoamGenerators.h"
#include "FoamEquilibrium.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamRandom.h"
#include "FoamTestUtilities.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>

using namespace foam;
using foamtest::Problems;

namespace
{
std::multiset<Index> Neighbours(const Mesh& m, Index f)
{
  std::multiset<Index> n;
  for (Index h : m.FaceHalfEdges(f))
  {
    n.insert(m.Face(Mesh::Twin(h)));
  }
  return n;
}

struct Around
{
  Index P, Q, R, S;
};

Around CellsAround(const Mesh& m, Index film)
{
  const Index h = 2 * film, t = h + 1;
  return { m.Face(h), m.Face(t), m.Face(m.NextAround(m.NextAround(h))),
    m.Face(m.NextAround(m.NextAround(t))) };
}

/** Flips the film and checks the neighbour changes of FOAM-PHYSICS.md exactly. */
void ExpectFlip(Mesh& m, Index film, double length)
{
  const Around c = CellsAround(m, film);
  std::vector<int> sides(m.NumberOfFaces());
  std::vector<std::multiset<Index>> before(m.NumberOfFaces());
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    sides[f] = m.Sides(f);
    before[f] = Neighbours(m, f);
  }
  ASSERT_EQ(T1Flip(m, film, length), T1Refusal::Done);
  const ValidationReport r = Validate(m);
  ASSERT_TRUE(r.Ok()) << Problems(r);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    auto expected = before[f];
    int dn = 0;
    if (f == c.P || f == c.Q)
    {
      expected.erase(expected.find(f == c.P ? c.Q : c.P));
      dn = -1;
    }
    if (f == c.R || f == c.S)
    {
      expected.insert(f == c.R ? c.S : c.R);
      dn = +1;
    }
    EXPECT_EQ(m.Sides(f), sides[f] + dn) << "cell " << f;
    EXPECT_EQ(Neighbours(m, f), expected) << "cell " << f;
  }
  // The new film: between R and S, of the given length, across the old midpoint.
  EXPECT_EQ(std::set<Index>({ m.Face(2 * film), m.Face(2 * film + 1) }), std::set<Index>({ c.R, c.S }));
  const Vec2 chord = m.Chord(2 * film);
  EXPECT_NEAR(std::hypot(chord.x, chord.y), length, 1e-12);
}
} // namespace

TEST(FoamTopology, T1InsideAPeriodicHoneycomb)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakePeriodicHoneycomb(6, 6, m, &err)) << err;
  // A film inside the rectangle, and one across its edge (non-zero offset).
  Index inside = None, across = None;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const bool crosses = m.halfEdges[2 * e].ox != 0 || m.halfEdges[2 * e].oy != 0;
    (crosses ? across : inside) = (crosses ? across : inside) == None ? e : (crosses ? across : inside);
  }
  ASSERT_NE(inside, None);
  ASSERT_NE(across, None);
  const Around c = CellsAround(m, inside);
  ExpectFlip(m, inside, 0.3);
  // Hexagons P, Q become pentagons and R, S heptagons: the 5-7 pair of a T1.
  EXPECT_EQ(m.Sides(c.P), 5);
  EXPECT_EQ(m.Sides(c.R), 7);
  ExpectFlip(m, across, 0.3);
  EXPECT_NEAR(TotalCellArea(m), m.lx * m.ly, 1e-12 * m.lx * m.ly);
}

TEST(FoamTopology, T1OnTheBoundary)
{
  // A flower: radial films have the ghost at their outer end; outer films border the ghost.
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeFlower(6, 1.0, m, &err)) << err;
  Index radial = None, outer = None;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Around c = CellsAround(m, e);
    if (radial == None && (c.R == m.ghost || c.S == m.ghost) && c.P != m.ghost && c.Q != m.ghost)
    {
      radial = e;
    }
    if (outer == None && (c.P == m.ghost || c.Q == m.ghost))
    {
      outer = e;
    }
  }
  ASSERT_NE(radial, None);
  ASSERT_NE(outer, None);
  Mesh a = m;
  ExpectFlip(a, radial, 0.2); // the centre now touches the ghost
  Mesh b = m;
  ExpectFlip(b, outer, 0.2); // a petal leaves the boundary... and its neighbours meet
}

TEST(FoamTopology, T1RefusalRules)
{
  Mesh d;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, 0.00025, d, &err)) << err;
  const Mesh copy = d;
  // Every film of a double bubble borders a two-sided cell.
  for (Index e = 0; e < 3; ++e)
  {
    EXPECT_EQ(T1Flip(d, e, 0.1), T1Refusal::CellWouldHaveOneSide);
  }
  EXPECT_TRUE(SameNetwork(d, copy)); // refused flips change nothing
  // In a periodic network of three cells, the third cell at both ends of any film is the same:
  // the new film would have that cell on both sides.
  GeneratorOptions o;
  o.boundary = Boundary::Periodic;
  o.cells = 3;
  Mesh p;
  ASSERT_TRUE(GenerateNetwork(o, p, &err)) << err;
  for (Index e = 0; e < p.NumberOfFilms(); ++e)
  {
    EXPECT_EQ(T1Flip(p, e, 0.1), T1Refusal::SameCellAtBothEnds) << e;
  }
  EXPECT_EQ(T1Flip(p, 0, -1.0), T1Refusal::BadLength);
  // A triple bubble's inner film can flip: two cells become lenses, the third meets the ghost.
  Mesh t;
  ASSERT_TRUE(MakeTripleBubble(1.0, 0.00025, t, &err)) << err;
  Index inner = None;
  for (Index e = 0; e < t.NumberOfFilms() && inner == None; ++e)
  {
    if (!t.IsGhost(t.Face(2 * e)) && !t.IsGhost(t.Face(2 * e + 1)))
    {
      inner = e;
    }
  }
  ASSERT_NE(inner, None);
  ASSERT_EQ(T1Flip(t, inner, 0.1), T1Refusal::Done);
  EXPECT_TRUE(ValidateTopology(t).Ok()) << Problems(ValidateTopology(t));
  std::multiset<int> sides;
  for (Index f = 0; f < 3; ++f)
  {
    sides.insert(t.Sides(f));
  }
  EXPECT_EQ(sides, (std::multiset<int>{ 2, 2, 4 }));
}

TEST(FoamTopology, ThousandsOfRandomFlipsKeepTheNetworkValid)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    GeneratorOptions o;
    o.boundary = b;
    o.cells = 150;
    o.seed = 4;
    Mesh m;
    std::string err;
    ASSERT_TRUE(GenerateNetwork(o, m, &err)) << err;
    Random rng(99);
    int made = 0, refused = 0;
    for (int k = 0; k < 3000; ++k)
    {
      const Index e = static_cast<Index>(rng.Uniform() * m.NumberOfFilms());
      const T1Refusal r = T1Flip(m, e, 0.1);
      (r == T1Refusal::Done ? made : refused)++;
      // Random flips of long films tangle the geometry; the topology must stay exact.
      const ValidationReport v = ValidateTopology(m);
      ASSERT_TRUE(v.Ok()) << "after flip " << k << " of film " << e << ": " << Problems(v);
    }
    EXPECT_GT(made, 2000);
    const foamtest::SideStats s = foamtest::Sides(m);
    if (b == Boundary::Periodic)
    {
      EXPECT_EQ(s.sumN, 6 * s.cells);
    }
    EXPECT_EQ(m.NumberOfCells(), 150);
  }
}

// ---- T2, two-sided removal, forced collapse --------------------------------------------------

namespace
{
using IdSet = std::multiset<std::int64_t>;

/** BubbleId -> multiset of neighbour BubbleIds (the ghost is -1), one entry per film. */
std::map<std::int64_t, IdSet> NeighbourIds(const Mesh& m)
{
  std::map<std::int64_t, IdSet> n;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    IdSet& s = n[m.cells[f].id];
    for (Index h : m.FaceHalfEdges(f))
    {
      s.insert(m.cells[m.Face(Mesh::Twin(h))].id);
    }
  }
  return n;
}

/** Removes cell f and checks the neighbour changes exactly (by BubbleId). */
void ExpectRemoval(Mesh& m, Index f)
{
  const int n = m.Sides(f);
  const std::int64_t id = m.cells[f].id;
  std::vector<std::int64_t> around;
  for (Index h : m.FaceHalfEdges(f))
  {
    around.push_back(m.cells[m.Face(Mesh::Twin(h))].id);
  }
  auto expected = NeighbourIds(m);
  expected.erase(id);
  for (std::int64_t a : around)
  {
    if (a < 0)
    {
      continue;
    }
    IdSet& s = expected[a];
    s.erase(s.find(id));
    if (n == 2)
    {
      // A lens: its two neighbours were joined by two films that become one.
      const std::int64_t other = a == around[0] ? around[1] : around[0];
      s.erase(s.find(other));
    }
  }
  const Index cells = m.NumberOfCells(), films = m.NumberOfFilms(), junctions = m.NumberOfJunctions();
  double total = 0.0;
  for (Index g = 0; g < m.NumberOfFaces(); ++g)
  {
    total += m.IsGhost(g) ? 0.0 : m.cells[g].targetArea;
  }
  std::vector<std::int64_t> reported;
  ASSERT_EQ(RemoveCell(m, f, &reported), RemovalRefusal::Done);
  EXPECT_EQ(reported, around);
  const ValidationReport r = Validate(m);
  ASSERT_TRUE(r.Ok()) << Problems(r);
  EXPECT_EQ(NeighbourIds(m), expected);
  EXPECT_EQ(FindCell(m, id), None);
  EXPECT_EQ(m.NumberOfCells(), cells - 1);
  EXPECT_EQ(m.NumberOfFilms(), films - 3);
  EXPECT_EQ(m.NumberOfJunctions(), junctions - 2);
  double after = 0.0;
  for (Index g = 0; g < m.NumberOfFaces(); ++g)
  {
    after += m.IsGhost(g) ? 0.0 : m.cells[g].targetArea;
  }
  bool ghostAround = false;
  for (std::int64_t a : around)
  {
    ghostAround = ghostAround || a < 0;
  }
  if (!ghostAround)
  {
    EXPECT_NEAR(after, total, 1e-12 * total); // the removed target area went to the neighbours
  }
}

bool Crosses(const Mesh& m, Index f)
{
  for (Index h : m.FaceHalfEdges(f))
  {
    if (m.halfEdges[h].ox != 0 || m.halfEdges[h].oy != 0)
    {
      return true;
    }
  }
  return false;
}

bool TouchesGhost(const Mesh& m, Index f)
{
  for (Index h : m.FaceHalfEdges(f))
  {
    if (m.IsGhost(m.Face(Mesh::Twin(h))))
    {
      return true;
    }
  }
  return false;
}

/** The first cell with n sides that passes the test and may be removed, or None. */
template <class Test>
Index FindRemovable(const Mesh& m, int n, Test test)
{
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f) && m.Sides(f) == n && test(f) && CheckRemoval(m, f) == RemovalRefusal::Done)
    {
      return f;
    }
  }
  return None;
}

Mesh Network(Boundary b, long long cells, std::uint64_t seed)
{
  GeneratorOptions o;
  o.boundary = b;
  o.cells = cells;
  o.seed = seed;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(o, m, &err)) << err;
  return m;
}

/** Shifts the whole periodic foam so that cell f straddles the rectangle's corner. */
void ShiftToCorner(Mesh& m, Index f)
{
  const Index h = m.cells[f].halfEdge;
  const Vec2 p = m.junctions[m.Origin(h)].pos + 0.5 * m.Chord(h);
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    m.junctions[v].pos = m.junctions[v].pos - p;
    m.WrapJunction(v);
  }
  ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  ASSERT_TRUE(Crosses(m, f));
}

/** Makes a two-sided cell: flips the films of a three-sided cell until one of them is a lens. */
Index MakeLens(Mesh& m, bool onBoundary)
{
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f) || m.Sides(f) != 3 || (onBoundary != (!m.IsPeriodic() && TouchesGhost(m, f))))
    {
      continue;
    }
    for (Index h : m.FaceHalfEdges(f))
    {
      const Index other = m.Face(Mesh::Twin(h));
      if (m.IsGhost(other) || m.Sides(other) < 5)
      {
        continue;
      }
      Mesh copy = m;
      if (T1Flip(copy, Mesh::FilmOf(h), 0.1) != T1Refusal::Done || copy.Sides(f) != 2)
      {
        continue;
      }
      for (Index g : copy.FaceHalfEdges(f))
      {
        copy.SetBulge(g, 0.5); // a lens of positive area: both films bulge out of it
      }
      if (Validate(copy).Ok() && CheckRemoval(copy, f) == RemovalRefusal::Done)
      {
        m = copy;
        return f;
      }
    }
  }
  return None;
}
} // namespace

TEST(FoamTopology, T2InsideOnTheBoundaryAndAcrossAPeriodicEdge)
{
  Mesh periodic = Network(Boundary::Periodic, 300, 2);
  Mesh free = Network(Boundary::Free, 300, 2);
  {
    SCOPED_TRACE("inside a periodic foam");
    Mesh m = periodic;
    const Index f = FindRemovable(m, 3, [&](Index g) { return !Crosses(m, g); });
    ASSERT_NE(f, None);
    ExpectRemoval(m, f);
  }
  {
    SCOPED_TRACE("across the periodic edge");
    Mesh m = periodic;
    const Index f = FindRemovable(m, 3, [&](Index) { return true; });
    ASSERT_NE(f, None);
    ShiftToCorner(m, f);
    ExpectRemoval(m, f);
  }
  {
    SCOPED_TRACE("inside a free cluster");
    Mesh m = free;
    const Index f = FindRemovable(m, 3, [&](Index g) { return !TouchesGhost(m, g); });
    ASSERT_NE(f, None);
    ExpectRemoval(m, f);
  }
  {
    SCOPED_TRACE("on the boundary of a free cluster");
    Mesh m = free;
    const Index f = FindRemovable(m, 3, [&](Index g) { return TouchesGhost(m, g); });
    ASSERT_NE(f, None);
    ExpectRemoval(m, f);
  }
}

TEST(FoamTopology, TwoSidedCellsInsideOnTheBoundaryAndAcrossAPeriodicEdge)
{
  {
    SCOPED_TRACE("inside a free cluster");
    Mesh m = Network(Boundary::Free, 300, 3);
    const Index f = MakeLens(m, false);
    ASSERT_NE(f, None);
    ExpectRemoval(m, f);
  }
  {
    SCOPED_TRACE("on the boundary of a free cluster");
    Mesh m = Network(Boundary::Free, 300, 3);
    const Index f = MakeLens(m, true);
    ASSERT_NE(f, None);
    ExpectRemoval(m, f);
  }
  {
    SCOPED_TRACE("periodic, moved across the edge");
    Mesh m = Network(Boundary::Periodic, 300, 3);
    const Index f = MakeLens(m, false);
    ASSERT_NE(f, None);
    ShiftToCorner(m, f);
    ExpectRemoval(m, f);
  }
}

TEST(FoamTopology, RemovalRefusalRules)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, 0.00025, m, &err)) << err;
  EXPECT_EQ(CheckRemoval(m, 0), RemovalRefusal::LastCells);
  EXPECT_EQ(CheckRemoval(m, m.ghost), RemovalRefusal::NotACell);
  EXPECT_EQ(CheckRemoval(m, 7), RemovalRefusal::NotACell);
  ASSERT_TRUE(MakeFlower(5, 1.0, m, &err)) << err; // cell 0: the pentagon
  EXPECT_EQ(CheckRemoval(m, 0), RemovalRefusal::WrongSides);
  ASSERT_TRUE(MakeTripleBubble(1.0, 0.00025, m, &err)) << err;
  // Three three-sided cells, each a neighbour of the others: removing one leaves two lenses.
  ASSERT_EQ(m.Sides(0), 3);
  const Mesh before = m;
  EXPECT_EQ(RemoveCell(m, 0), RemovalRefusal::Done);
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_EQ(m.Sides(0), 2);
  EXPECT_EQ(m.Sides(1), 2);
  EXPECT_EQ(RemoveCell(m, 0), RemovalRefusal::LastCells);
  // NeighbourTooSmall cannot be reached from a valid network: a lens between R and S has R and S
  // meeting at both its tips, so a three-sided R would border S twice and have a film with S on
  // both sides; two adjacent lenses inside a cell would make that cell's boundary two cycles.
  // The rule stays as a guard (it is checked before anything changes).
}

TEST(FoamTopology, ForcedCollapseRemovesTheChosenCellsAndNothingElse)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = Network(b, 200, 6);
    std::set<std::int64_t> ids;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        ids.insert(m.cells[f].id);
      }
    }
    Random rng(5);
    std::set<std::int64_t> chosen;
    while (chosen.size() < 30)
    {
      chosen.insert(m.cells[static_cast<Index>(rng.Uniform() * m.NumberOfCells())].id);
    }
    int flips = 0;
    for (std::int64_t id : chosen)
    {
      const CollapseResult r = CollapseCell(m, id, 0.02);
      ASSERT_EQ(r.result, RemovalRefusal::Done) << "BubbleId " << id << ": " << RemovalRefusalName(r.result);
      flips += r.t1Flips;
      ids.erase(id);
      const ValidationReport v = ValidateTopology(m);
      ASSERT_TRUE(v.Ok()) << Problems(v);
    }
    EXPECT_GT(flips, 30);
    std::set<std::int64_t> left;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        left.insert(m.cells[f].id);
      }
    }
    EXPECT_EQ(left, ids);
  }
}

TEST(FoamTopology, ThousandsOfRandomEventsKeepTheNetworkValid)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Random rng(17);
    int removed = 0, flips = 0, refused = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
    {
      Mesh m = Network(b, 300, seed);
      while (m.NumberOfCells() > 5)
      {
        // A random flip, then a random cell collapses.
        const Index e = static_cast<Index>(rng.Uniform() * m.NumberOfFilms());
        flips += T1Flip(m, e, 0.05) == T1Refusal::Done;
        const Index f = static_cast<Index>(rng.Uniform() * m.NumberOfCells());
        const CollapseResult r = CollapseCell(m, m.cells[f].id, 0.05); // real cells come first
        flips += r.t1Flips;
        if (r.result == RemovalRefusal::Done)
        {
          ++removed;
        }
        else
        {
          ++refused;
          if (refused > 100000)
          {
            break;
          }
        }
        const ValidationReport v = ValidateTopology(m);
        ASSERT_TRUE(v.Ok()) << "after " << removed << " removals: " << Problems(v);
        const foamtest::SideStats s = foamtest::Sides(m);
        if (b == Boundary::Periodic)
        {
          ASSERT_EQ(s.sumN, 6 * s.cells);
        }
        else
        {
          ASSERT_EQ(m.NumberOfJunctions(), 2 * (m.NumberOfCells() - 1));
          ASSERT_EQ(m.NumberOfFilms(), 3 * (m.NumberOfCells() - 1));
        }
      }
      EXPECT_LE(m.NumberOfCells(), 5);
    }
    EXPECT_GT(removed, 1000);
    EXPECT_GT(flips, 1000);
    std::cout << BoundaryName(b) << ": " << removed << " removals, " << flips << " flips, "
              << refused << " refused\n";
  }
}

TEST(Topology, RenumberingAlongAHilbertCurveKeepsTheNetworkAndOrdersIt)
{
  // 5 x 4 copies of a relaxed 300-cell torus and a relaxed free cluster, their cells then
  // numbered at random: renumbered, each is the same valid
  // network (every BubbleId's cell with its pressure, target, area and neighbours; the same
  // energy and junction angles, so an equilibrium stays one), and its consecutive cells are
  // neighbours (a mean step of at most 2.5 cell spacings, against more before).
  for (Boundary b : { Boundary::Periodic, Boundary::Free })
  {
    SCOPED_TRACE(BoundaryName(b));
    GeneratorOptions o;
    o.boundary = b;
    o.cells = b == Boundary::Periodic ? 300 : 2000;
    Mesh m;
    std::string err;
    ASSERT_TRUE(GenerateNetwork(o, m, &err)) << err;
    ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(200, 0.05)).converged);
    if (b == Boundary::Periodic)
    {
      Mesh tiled;
      ASSERT_TRUE(TilePeriodic(m, 5, 4, tiled, &err)) << err;
      m = std::move(tiled);
    }
    // The real cells numbered at random (the ghost stays last).
    const Index cells = m.NumberOfCells();
    std::vector<Index> shuffled(cells);
    for (Index f = 0; f < cells; ++f)
    {
      shuffled[f] = f;
    }
    std::mt19937_64 random(7);
    std::shuffle(shuffled.begin(), shuffled.end(), random);
    Mesh r = m;
    for (Index f = 0; f < cells; ++f)
    {
      r.cells[shuffled[f]] = m.cells[f];
    }
    for (HalfEdge& h : r.halfEdges)
    {
      h.face = h.face < cells ? shuffled[h.face] : h.face;
    }
    m = std::move(r);
    ASSERT_TRUE(Validate(m).Ok()) << Validate(m).Summary();
    auto meanStep = [](const Mesh& n) {
      double sum = 0.0;
      for (Index f = 1; f < n.NumberOfCells(); ++f)
      {
        const Vec2 a = n.junctions[n.Origin(n.cells[f - 1].halfEdge)].pos;
        const Vec2 c = n.junctions[n.Origin(n.cells[f].halfEdge)].pos;
        double dx = c.x - a.x, dy = c.y - a.y;
        if (n.IsPeriodic())
        {
          dx -= n.lx * std::round(dx / n.lx);
          dy -= n.ly * std::round(dy / n.ly);
        }
        sum += std::hypot(dx, dy);
      }
      return sum / (n.NumberOfCells() - 1);
    };
    const Mesh before = m;
    const std::vector<Index> face = RenumberAlongHilbertCurve(m);
    ASSERT_EQ(face.size(), static_cast<std::size_t>(before.NumberOfFaces()));
    ASSERT_TRUE(Validate(m).Ok()) << Validate(m).Summary();
    ASSERT_EQ(m.NumberOfJunctions(), before.NumberOfJunctions());
    ASSERT_EQ(m.NumberOfFilms(), before.NumberOfFilms());
    EXPECT_EQ(m.ghost, before.ghost);
    for (Index f = 0; f < before.NumberOfFaces(); ++f)
    {
      const Cell& was = before.cells[f];
      const Cell& is = m.cells[face[f]];
      ASSERT_EQ(is.id, was.id);
      EXPECT_EQ(is.pressure, was.pressure);
      EXPECT_EQ(is.targetArea, was.targetArea);
      if (!before.IsGhost(f))
      {
        EXPECT_NEAR(CellArea(m, face[f]), CellArea(before, f), 1e-14);
        std::multiset<std::int64_t> nb, nw;
        for (Index g : Neighbours(m, face[f]))
        {
          nb.insert(m.cells[g].id);
        }
        for (Index g : Neighbours(before, f))
        {
          nw.insert(before.cells[g].id);
        }
        EXPECT_EQ(nb, nw);
      }
    }
    SolveOptions s;
    const EquilibriumReport rb = Measure(before, s), rm = Measure(m, s);
    EXPECT_NEAR(rm.energy, rb.energy, 1e-13 * rb.energy);
    EXPECT_NEAR(rm.maxAngleError, rb.maxAngleError, 1e-9);
    const double stepBefore = meanStep(before), stepAfter = meanStep(m);
    std::cout << BoundaryName(b) << ": mean step between cells " << stepBefore << " -> "
              << stepAfter << "\n";
    EXPECT_LT(stepAfter, 2.5);
    EXPECT_GT(stepBefore, 5.0 * stepAfter);
  }
}
