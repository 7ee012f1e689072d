// The mesh, its builder and the validator: every invariant, and each kind of corruption caught.
#include "FoamGenerators.h"
#include "FoamMesh.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace foam;
using foamtest::HasProblem;
using foamtest::Problems;

namespace
{
Mesh Flower(int n = 5)
{
  Mesh m;
  std::string err;
  EXPECT_TRUE(MakeFlower(n, 1.0, m, &err)) << err;
  return m;
}

Mesh PeriodicHoneycomb()
{
  Mesh m;
  std::string err;
  EXPECT_TRUE(MakePeriodicHoneycomb(4, 4, m, &err)) << err;
  return m;
}

/** A film between two real cells. */
Index InteriorFilm(const Mesh& m)
{
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    if (!m.IsGhost(m.Face(2 * e)) && !m.IsGhost(m.Face(2 * e + 1)))
    {
      return e;
    }
  }
  return None;
}
} // namespace

TEST(FoamMesh, AdjacencyOfAFlower)
{
  const Mesh m = Flower(5);
  ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_EQ(m.NumberOfCells(), 6);
  EXPECT_EQ(m.NumberOfFaces(), 7);
  EXPECT_EQ(m.ghost, 6);
  EXPECT_EQ(m.Sides(0), 5);
  EXPECT_EQ(m.Sides(m.ghost), 5);
  for (Index f = 1; f <= 5; ++f)
  {
    EXPECT_EQ(m.Sides(f), 4);
  }
  for (Index h = 0; h < m.NumberOfHalfEdges(); ++h)
  {
    EXPECT_EQ(Mesh::Twin(Mesh::Twin(h)), h);
    EXPECT_EQ(m.Prev(m.Next(h)), h);
    EXPECT_EQ(m.Dest(h), m.Origin(m.Next(h)));
    EXPECT_EQ(m.Origin(m.NextAround(h)), m.Origin(h));
    EXPECT_EQ(m.Bulge(h), -m.Bulge(Mesh::Twin(h)));
  }
  // The central cell's neighbours are the five petals, each once.
  std::vector<int> seen(7, 0);
  for (Index h : m.FaceHalfEdges(0))
  {
    seen[m.Face(Mesh::Twin(h))]++;
  }
  EXPECT_EQ(seen, (std::vector<int>{ 0, 1, 1, 1, 1, 1, 0 }));
}

TEST(FoamMesh, PersistentIdsAreNeverReused)
{
  Mesh m = Flower(4);
  EXPECT_EQ(m.nextId, 5);
  const auto a = m.NewId();
  const auto b = m.NewId();
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 6);
  EXPECT_EQ(m.nextId, 7);
  // An id at or beyond nextId is invalid: it could be handed out again.
  m.cells[0].id = m.nextId;
  EXPECT_TRUE(HasProblem(Validate(m), "id", "cell 0 (id 7)")) << Problems(Validate(m));
}

TEST(FoamMesh, SameNetworkNamesTheDifference)
{
  const Mesh a = Flower(5);
  Mesh b = a;
  std::string why;
  EXPECT_TRUE(SameNetwork(a, b, &why)) << why;
  b.junctions[3].pos.x += 1e-15;
  EXPECT_FALSE(SameNetwork(a, b, &why));
  EXPECT_NE(why.find("junction x 3"), std::string::npos) << why;
  b = a;
  b.cells[2].pressure = 1.5;
  EXPECT_FALSE(SameNetwork(a, b, &why));
  EXPECT_NE(why.find("cell pressure 2"), std::string::npos) << why;
  // The stored start of a cycle carries no information.
  b = a;
  b.cells[0].halfEdge = b.Next(b.cells[0].halfEdge);
  EXPECT_TRUE(SameNetwork(a, b, &why)) << why;
}

TEST(FoamMesh, BuilderRefusesAFourValentJunction)
{
  // Four unit squares around (1,1): the centre (junction 0) joins four films.
  MeshBuilder b(Boundary::Free);
  Index v[3][3];
  v[1][1] = b.AddJunction({ 1.0, 1.0 });
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      if (i != 1 || j != 1)
      {
        v[i][j] = b.AddJunction({ double(i), double(j) });
      }
    }
  }
  auto film = [&](Index p, Index q) { return 2 * b.AddFilm(p, q); };
  const Index h00 = film(v[0][0], v[1][0]), h10 = film(v[1][0], v[2][0]);
  const Index h02 = film(v[2][0], v[2][1]), h12 = film(v[2][1], v[2][2]);
  const Index h22 = film(v[2][2], v[1][2]), h21 = film(v[1][2], v[0][2]);
  const Index h20 = film(v[0][2], v[0][1]), h01 = film(v[0][1], v[0][0]);
  const Index cx0 = film(v[1][0], v[1][1]), cx1 = film(v[1][1], v[1][2]);
  const Index cy0 = film(v[0][1], v[1][1]), cy1 = film(v[1][1], v[2][1]);
  b.AddCell({ h00, cx0, Mesh::Twin(cy0), h01 }, 1, 1, 0);
  b.AddCell({ h10, h02, Mesh::Twin(cy1), Mesh::Twin(cx0) }, 1, 1, 1);
  b.AddCell({ cy1, h12, h22, Mesh::Twin(cx1) }, 1, 1, 2);
  b.AddCell({ cy0, cx1, h21, h20 }, 1, 1, 3);
  Mesh m;
  std::string err;
  EXPECT_FALSE(b.Build(m, &err));
  EXPECT_NE(err.find("junction 0"), std::string::npos) << err;
  EXPECT_NE(err.find("joins 4 films"), std::string::npos) << err;
}

TEST(FoamMesh, BuilderRefusesAPinchedCluster)
{
  // Two triangles touching at one point: the outside meets that point twice.
  MeshBuilder b(Boundary::Free);
  const Index c = b.AddJunction({ 0, 0 });
  const Index p1 = b.AddJunction({ 1, -1 }), p2 = b.AddJunction({ 1, 1 });
  const Index q1 = b.AddJunction({ -1, 1 }), q2 = b.AddJunction({ -1, -1 });
  auto film = [&](Index p, Index q) { return 2 * b.AddFilm(p, q); };
  b.AddCell({ film(c, p1), film(p1, p2), film(p2, c) }, 1, 1, 0);
  b.AddCell({ film(c, q1), film(q1, q2), film(q2, c) }, 1, 1, 1);
  Mesh m;
  std::string err;
  EXPECT_FALSE(b.Build(m, &err));
  EXPECT_NE(err.find("touches the outside twice"), std::string::npos) << err;
}

TEST(FoamMesh, BuilderRefusesTwoSeparateClusters)
{
  MeshBuilder b(Boundary::Free);
  Mesh a = Flower(3);
  // Two copies of a three-petal flower, side by side, not touching.
  for (int copy = 0; copy < 2; ++copy)
  {
    const Index base = copy * a.NumberOfJunctions();
    for (const Junction& j : a.junctions)
    {
      b.AddJunction({ j.pos.x + 10.0 * copy, j.pos.y });
    }
    const Index films0 = copy * a.NumberOfFilms();
    for (Index e = 0; e < a.NumberOfFilms(); ++e)
    {
      b.AddFilm(base + a.Origin(2 * e), base + a.Dest(2 * e));
    }
    for (Index f = 0; f < a.NumberOfCells(); ++f)
    {
      std::vector<Index> cyc;
      for (Index h : a.FaceHalfEdges(f))
      {
        cyc.push_back(2 * films0 + h);
      }
      b.AddCell(cyc, 1.0, 1.0, copy * 10 + f);
    }
  }
  Mesh m;
  std::string err;
  EXPECT_FALSE(b.Build(m, &err));
  EXPECT_NE(err.find("not one closed loop"), std::string::npos) << err;
}

TEST(FoamMesh, ValidatorCatchesABrokenTwin)
{
  Mesh m = Flower();
  const Index e = InteriorFilm(m);
  // The twin of 2e now starts somewhere else than where 2e ends.
  m.halfEdges[2 * e + 1].origin = m.Origin(2 * e);
  const ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "twin", "half-edge " + std::to_string(2 * e))) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesABrokenCycle)
{
  Mesh m = Flower();
  const Index h = m.cells[0].halfEdge;
  const Index other = m.cells[1].halfEdge;
  m.halfEdges[h].next = other; // the central cell now runs into a petal
  const ValidationReport r = Validate(m);
  EXPECT_FALSE(r.Ok());
  EXPECT_TRUE(HasProblem(r, "cycle", "half-edge " + std::to_string(h)) ||
    HasProblem(r, "links", "half-edge " + std::to_string(h)))
    << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesAnOutOfRangeIndex)
{
  Mesh m = Flower();
  m.halfEdges[3].next = m.NumberOfHalfEdges() + 7;
  const ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "range", "half-edge 3")) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesAFaceTouchingItself)
{
  Mesh m = Flower();
  const Index e = InteriorFilm(m);
  m.halfEdges[2 * e + 1].face = m.Face(2 * e);
  const ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "self-contact", "film " + std::to_string(e))) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesANonTrivalentJunction)
{
  Mesh m = Flower();
  // Hand one film end over to a neighbouring junction: one junction gets 4, one gets 2.
  const Index h = m.junctions[0].halfEdge;
  const Index target = m.Dest(h);
  const Index moved = m.NextAround(h);
  m.halfEdges[moved].origin = target;
  const ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "trivalence", "junction 0")) << Problems(r);
  EXPECT_TRUE(HasProblem(r, "trivalence", "junction " + std::to_string(target))) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesGhostRules)
{
  {
    Mesh m = Flower();
    m.ghost = None;
    const ValidationReport r = Validate(m);
    EXPECT_TRUE(HasProblem(r, "ghost", "network")) << Problems(r);
  }
  {
    Mesh m = Flower();
    m.halfEdges[4].ox = 1;
    m.halfEdges[5].ox = -1;
    const ValidationReport r = Validate(m);
    EXPECT_TRUE(HasProblem(r, "offset", "half-edge 4")) << Problems(r);
  }
  {
    Mesh m = PeriodicHoneycomb();
    ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
    m.ghost = 3;
    const ValidationReport r = Validate(m);
    EXPECT_TRUE(HasProblem(r, "ghost", "network")) << Problems(r);
  }
}

TEST(FoamMesh, ValidatorCatchesPeriodicOffsets)
{
  Mesh m = PeriodicHoneycomb();
  // Opposite offsets on both half-edges, but the cells on both sides no longer close.
  m.halfEdges[6].ox += 1;
  m.halfEdges[7].ox -= 1;
  ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "offset")) << Problems(r);
  EXPECT_NE(Problems(r).find("wraps around the torus"), std::string::npos) << Problems(r);
  // Offsets that are not opposite.
  m = PeriodicHoneycomb();
  m.halfEdges[6].oy += 1;
  r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "offset", "film 3")) << Problems(r);
  // A junction outside the rectangle.
  m = PeriodicHoneycomb();
  m.junctions[2].pos.x += m.lx;
  r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "period", "junction 2")) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesAnEulerViolation)
{
  // A torus network declared free, with one cell playing the ghost: every local rule holds,
  // only the Euler relations of a free cluster do not.
  Mesh m = PeriodicHoneycomb();
  m.boundary = Boundary::Free;
  for (auto& h : m.halfEdges)
  {
    h.ox = h.oy = 0;
  }
  m.ghost = m.NumberOfFaces() - 1;
  m.lx = m.ly = 0.0;
  const ValidationReport r = Validate(m);
  EXPECT_TRUE(HasProblem(r, "euler", "network")) << Problems(r);
}

TEST(FoamMesh, ValidatorCatchesBadData)
{
  {
    Mesh m = Flower();
    m.junctions[1].pos.y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(HasProblem(Validate(m), "finite", "junction 1")) << Problems(Validate(m));
  }
  {
    Mesh m = Flower();
    m.cells[2].pressure = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(HasProblem(Validate(m), "finite", "cell 2 (id 2)")) << Problems(Validate(m));
  }
  {
    Mesh m = Flower();
    m.cells[1].targetArea = -1.0;
    EXPECT_TRUE(HasProblem(Validate(m), "area", "cell 1 (id 1)")) << Problems(Validate(m));
  }
  {
    Mesh m = Flower();
    m.bulges[2] = 4.0;
    EXPECT_TRUE(HasProblem(Validate(m), "bulge", "film 2")) << Problems(Validate(m));
  }
  {
    Mesh m = Flower();
    m.cells[3].id = m.cells[1].id;
    EXPECT_TRUE(HasProblem(Validate(m), "id")) << Problems(Validate(m));
  }
}

TEST(FoamMesh, ReportSummaryIsOneLine)
{
  Mesh m = Flower();
  m.junctions[1].pos.x = std::numeric_limits<double>::quiet_NaN();
  m.cells[1].targetArea = 0.0;
  const ValidationReport r = Validate(m);
  EXPECT_EQ(r.count, 2u);
  const std::string s = r.Summary();
  EXPECT_EQ(s.find('\n'), std::string::npos);
  EXPECT_NE(s.find("junction 1"), std::string::npos) << s;
  EXPECT_NE(s.find("1 more problem"), std::string::npos) << s;
}

TEST(FoamMesh, ValidatorCatchesTurnedAndMiscoveredNetworks)
{
  {
    // A mirrored cluster: same topology, every cell clockwise (negative area).
    Mesh m = Flower();
    for (auto& j : m.junctions)
    {
      j.pos.x = -j.pos.x;
    }
    for (auto& b : m.bulges)
    {
      b = -b;
    }
    const ValidationReport r = Validate(m);
    EXPECT_TRUE(HasProblem(r, "area", "cell 0 (id 0)")) << Problems(r);
  }
  {
    // A periodic network whose offsets were all dropped covers the torus a wrong number of times.
    Mesh m = PeriodicHoneycomb();
    for (auto& h : m.halfEdges)
    {
      h.ox = h.oy = 0;
    }
    const ValidationReport r = Validate(m);
    EXPECT_FALSE(r.Ok()) << Problems(r);
  }
  {
    Mesh m = Flower();
    m.junctions[1].pos = m.junctions[m.Dest(m.junctions[1].halfEdge)].pos;
    const ValidationReport r = Validate(m);
    EXPECT_TRUE(HasProblem(r, "length")) << Problems(r);
  }
  {
    Mesh m = Flower();
    m.lx = 1e300;
    EXPECT_TRUE(HasProblem(Validate(m), "period", "network")) << Problems(Validate(m));
  }
  {
    Mesh m = PeriodicHoneycomb();
    m.halfEdges[0].ox += 200;
    m.halfEdges[1].ox -= 200;
    EXPECT_TRUE(HasProblem(Validate(m), "offset", "film 0")) << Problems(Validate(m));
  }
}

TEST(FoamMesh, ScalingKeepsLaplacePressures)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.5, m, &err)) << err;
  const double dp = m.cells[0].pressure - 1.0;
  m.Scale(2.0);
  EXPECT_NEAR(m.cells[0].pressure - 1.0, dp / 2.0, 1e-15); // curvature halves
  EXPECT_EQ(m.cells[m.ghost].pressure, 1.0);
  EXPECT_NEAR(m.cells[0].targetArea + m.cells[1].targetArea, 8.0, 1e-12);
  // Periodic junctions stay inside the rectangle.
  Mesh p = PeriodicHoneycomb();
  p.Scale(1.0 / 3.0);
  EXPECT_TRUE(Validate(p).Ok()) << Problems(Validate(p));
}
