// T1 flips: exact neighbour changes inside, on the boundary and across a periodic edge; the
// validator after thousands of random flips; the refusal rules.
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamRandom.h"
#include "FoamTestUtilities.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <algorithm>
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
