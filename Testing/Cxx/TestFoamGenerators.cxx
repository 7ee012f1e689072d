// Generated networks: Euler relations, validity, mean area, reproducibility, exact clusters and
// Poisson-Voronoi statistics (FOAM-PHYSICS.md).
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

using namespace foam;
using foamtest::Problems;

namespace
{
Mesh Generate(NetworkKind kind, Boundary b, long long cells, std::uint64_t seed = 1, int lloyd = 0)
{
  GeneratorOptions o;
  o.kind = kind;
  o.boundary = b;
  o.cells = cells;
  o.seed = seed;
  o.lloyd = lloyd;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(o, m, &err)) << err;
  return m;
}

void ExpectEuler(const Mesh& m)
{
  const long long V = m.NumberOfJunctions(), E = m.NumberOfFilms(), F = m.NumberOfCells();
  EXPECT_EQ(2 * E, 3 * V);
  long long sum = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      sum += 6 - m.Sides(f);
    }
  }
  if (m.IsPeriodic())
  {
    EXPECT_EQ(V - E + F, 0);
    EXPECT_EQ(sum, 0); // the mean of n is exactly 6
  }
  else
  {
    EXPECT_EQ(V, 2 * (F - 1));
    EXPECT_EQ(E, 3 * (F - 1));
    EXPECT_EQ(sum, 6 + m.Sides(m.ghost));
  }
}

void ExpectUnitMeanAreaAndTargets(const Mesh& m)
{
  double total = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const double a = CellArea(m, f);
    EXPECT_GT(a, 0.0) << "cell " << f;
    EXPECT_NEAR(m.cells[f].targetArea, a, 1e-12 * std::max(1.0, a)) << "cell " << f;
    total += a;
  }
  EXPECT_NEAR(total / m.NumberOfCells(), 1.0, 1e-12);
  if (m.IsPeriodic())
  {
    EXPECT_NEAR(total, m.lx * m.ly, 1e-12 * total);
  }
}
} // namespace

// ---------------------------------------------------------------------------------------------
using Case = std::tuple<NetworkKind, Boundary, long long, std::uint64_t>;
class GeneratedNetwork : public ::testing::TestWithParam<Case>
{
};

TEST_P(GeneratedNetwork, EulerValidityAndUnitMeanArea)
{
  const auto [kind, boundary, cells, seed] = GetParam();
  const Mesh m = Generate(kind, boundary, cells, seed);
  const ValidationReport r = Validate(m);
  ASSERT_TRUE(r.Ok()) << Problems(r);
  EXPECT_EQ(m.NumberOfCells(), cells);
  ExpectEuler(m);
  ExpectUnitMeanAreaAndTargets(m);
  // Ids 0..N-1, next id N.
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    EXPECT_EQ(m.cells[f].id, f);
  }
  EXPECT_EQ(m.nextId, cells);
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info)
{
  const auto [kind, boundary, cells, seed] = info.param;
  return std::string(NetworkKindName(kind)) + "_" + BoundaryName(boundary) + "_" +
    std::to_string(cells) + "_seed" + std::to_string(seed);
}

INSTANTIATE_TEST_SUITE_P(FreeVoronoi, GeneratedNetwork,
  ::testing::Combine(::testing::Values(NetworkKind::Voronoi), ::testing::Values(Boundary::Free),
    ::testing::Values(2LL, 3LL, 4LL, 7LL, 20LL, 100LL, 1000LL, 20000LL),
    ::testing::Values(1ULL, 2ULL, 12345ULL)),
  CaseName);
INSTANTIATE_TEST_SUITE_P(PeriodicVoronoi, GeneratedNetwork,
  ::testing::Combine(::testing::Values(NetworkKind::Voronoi), ::testing::Values(Boundary::Periodic),
    ::testing::Values(8LL, 20LL, 100LL, 1000LL, 20000LL), ::testing::Values(1ULL, 2ULL, 12345ULL)),
  CaseName);
INSTANTIATE_TEST_SUITE_P(Honeycomb, GeneratedNetwork,
  ::testing::Combine(::testing::Values(NetworkKind::Honeycomb),
    ::testing::Values(Boundary::Free, Boundary::Periodic),
    ::testing::Values(4LL, 12LL, 100LL, 1200LL), ::testing::Values(1ULL)),
  CaseName);

// ---------------------------------------------------------------------------------------------
TEST(FoamGenerators, SameSeedSameNetworkOtherSeedOther)
{
  const long long n = foamtest::Scaled(3000, 600); // (a sanitizer tree: CGAL is slow there)
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    const Mesh a = Generate(NetworkKind::Voronoi, b, n, 77, 2);
    const Mesh c = Generate(NetworkKind::Voronoi, b, n, 77, 2);
    std::string why;
    EXPECT_TRUE(SameNetwork(a, c, &why)) << why;
    const Mesh d = Generate(NetworkKind::Voronoi, b, n, 78, 2);
    EXPECT_FALSE(SameNetwork(a, d));
  }
}

TEST(FoamGenerators, VoronoiCellsAndJunctionsAreNumberedAlongTheirPositions)
{
  // The cells follow a Hilbert curve over the sites, and the junctions the cells: consecutive
  // numbers are neighbours (a mean step of one to two cell spacings, where numbers in the order
  // the sites were drawn would step a third of the network's width on average).
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh m = Generate(NetworkKind::Voronoi, b, 10000);
    auto step = [&](Vec2 a, Vec2 c) {
      double dx = c.x - a.x, dy = c.y - a.y;
      if (m.IsPeriodic())
      {
        dx -= m.lx * std::round(dx / m.lx);
        dy -= m.ly * std::round(dy / m.ly);
      }
      return std::hypot(dx, dy);
    };
    double cells = 0.0, junctions = 0.0;
    int n = 0;
    Vec2 last{};
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (m.IsGhost(f))
      {
        continue;
      }
      const Vec2 p = m.junctions[m.Origin(m.cells[f].halfEdge)].pos;
      cells += n++ > 0 ? step(last, p) : 0.0;
      last = p;
    }
    for (Index v = 1; v < m.NumberOfJunctions(); ++v)
    {
      junctions += step(m.junctions[v - 1].pos, m.junctions[v].pos);
    }
    cells /= n - 1;
    junctions /= m.NumberOfJunctions() - 1;
    std::cout << BoundaryName(b) << ": mean step " << cells << " between cells, " << junctions
              << " between junctions\n";
    EXPECT_LT(cells, 2.5);
    EXPECT_LT(junctions, 2.5);
  }
}

TEST(FoamGenerators, SmallPeriodicNetworks)
{
  // Down to three cells. CGAL keeps tiny periodic triangulations in a 9-sheeted covering; the
  // generator then triangulates 5 x 5 copies, and draws again (from the same seed's stream) when a
  // cell would border itself.
  for (long long n = 3; n <= 12; ++n)
  {
    for (std::uint64_t seed : { 1ULL, 2ULL, 3ULL })
    {
      const Mesh m = Generate(NetworkKind::Voronoi, Boundary::Periodic, n, seed);
      ASSERT_TRUE(Validate(m).Ok()) << n << ": " << Problems(Validate(m));
      EXPECT_EQ(m.NumberOfCells(), n);
      ExpectEuler(m);
      ExpectUnitMeanAreaAndTargets(m);
    }
  }
  // Two periodic cells cannot avoid bordering themselves: every junction would need three
  // different cells.
  GeneratorOptions o;
  o.boundary = Boundary::Periodic;
  o.cells = 2;
  Mesh m;
  std::string err;
  EXPECT_FALSE(GenerateNetwork(o, m, &err));
  EXPECT_NE(err.find("--cells must be between 3"), std::string::npos) << err;
}

TEST(FoamGenerators, PeriodicPoissonVoronoiStatistics)
{
  // Hinde & Miles (1980): p(5..7) = 0.2594, 0.2945, 0.1989; mu2 = 1.781. With 200,000 cells the
  // standard errors are about 0.001 for p(n) and 0.006 for mu2; the bounds are about 5 of them
  // (a sanitizer tree: 20,000 cells, the bounds the same number of standard errors).
  const long long n = foamtest::Scaled(200000, 20000);
  const double k = std::sqrt(200000.0 / static_cast<double>(n));
  const Mesh m = Generate(NetworkKind::Voronoi, Boundary::Periodic, n, 2026);
  const foamtest::SideStats s = foamtest::Sides(m);
  EXPECT_EQ(s.sumN, 6LL * s.cells); // <n> = 6 exactly
  EXPECT_NEAR(s.P(4), 0.1068, 0.005 * k);
  EXPECT_NEAR(s.P(5), 0.2594, 0.006 * k);
  EXPECT_NEAR(s.P(6), 0.2945, 0.006 * k);
  EXPECT_NEAR(s.P(7), 0.1989, 0.005 * k);
  EXPECT_NEAR(s.P(8), 0.0902, 0.004 * k);
  EXPECT_NEAR(s.mu2, 1.781, 0.03 * k);
}

TEST(FoamGenerators, FreePoissonVoronoiInteriorStatistics)
{
  // Interior cells of a large free cluster: the boundary is left out, as statistics do.
  // (A sanitizer tree: 10,000 cells, the bounds the same number of standard errors.)
  const long long n = foamtest::Scaled(100000, 10000);
  const double k = std::sqrt(100000.0 / static_cast<double>(n));
  const Mesh m = Generate(NetworkKind::Voronoi, Boundary::Free, n, 5);
  const foamtest::SideStats s = foamtest::Sides(m, true);
  // The boundary, about sqrt(n) cells: at most 5,000 of 100,000 (15.8 sqrt(n)).
  EXPECT_GT(s.cells, static_cast<double>(n) - 5000.0 / k);
  EXPECT_NEAR(s.P(6), 0.2945, 0.008 * k);
  EXPECT_NEAR(s.mu2, 1.781, 0.04 * k);
  EXPECT_NEAR(s.mean, 6.0, 0.02 * k);
}

TEST(FoamGenerators, LloydIterationsOrderTheFoam)
{
  // (A sanitizer tree: 300 cells, where the 90 Lloyd triangulations of 5,000 cells take many
  // minutes; at 300 cells raw mu2 = 1.63, ordered 0.37 and p(6) = 0.63 periodic, free mu2 0.32.)
  const long long n = foamtest::Scaled(5000, 300);
  const auto raw = foamtest::Sides(Generate(NetworkKind::Voronoi, Boundary::Periodic, n, 3));
  const auto ordered =
    foamtest::Sides(Generate(NetworkKind::Voronoi, Boundary::Periodic, n, 3, 30));
  EXPECT_GT(raw.mu2, 1.5);
  EXPECT_LT(ordered.mu2, 0.5 * raw.mu2);
  EXPECT_GT(ordered.P(6), 0.6);
  const auto freeOrdered =
    foamtest::Sides(Generate(NetworkKind::Voronoi, Boundary::Free, n, 3, 30), true);
  EXPECT_LT(freeOrdered.mu2, 0.8);
}

TEST(FoamGenerators, Polydispersity)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    GeneratorOptions o;
    o.boundary = b;
    o.cells = foamtest::Scaled(20000, 4000); // CV's standard error 0.0015 (0.0034 at 4,000)
    o.polydispersity = 0.3;
    Mesh poly;
    std::string err;
    ASSERT_TRUE(GenerateNetwork(o, poly, &err)) << err;
    o.polydispersity = 0.0;
    Mesh mono;
    ASSERT_TRUE(GenerateNetwork(o, mono, &err)) << err;
    // Same geometry, target areas = areas times factors of mean 1 and CV 0.3.
    double sum = 0.0, sum2 = 0.0, total = 0.0;
    std::string why;
    EXPECT_EQ(poly.junctions.size(), mono.junctions.size());
    EXPECT_EQ(poly.junctions[7].pos.x, mono.junctions[7].pos.x);
    for (Index f = 0; f < poly.NumberOfCells(); ++f)
    {
      const double x = poly.cells[f].targetArea / mono.cells[f].targetArea;
      sum += x;
      sum2 += x * x;
      total += poly.cells[f].targetArea;
    }
    const double n = poly.NumberOfCells();
    const double mean = sum / n;
    const double cv = std::sqrt(sum2 / n - mean * mean) / mean;
    EXPECT_NEAR(cv, 0.3, 0.015);
    EXPECT_NEAR(total, b == Boundary::Periodic ? poly.lx * poly.ly : n, 1e-9 * n);
    EXPECT_TRUE(Validate(poly).Ok());
  }
}

// ---------------------------------------------------------------------------------------------
TEST(FoamGenerators, PeriodicHoneycombIsExact)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakePeriodicHoneycomb(6, 4, m, &err)) << err;
  ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  const double a = std::sqrt(2.0 / (3.0 * std::sqrt(3.0)));
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    EXPECT_EQ(m.Sides(f), 6);
    EXPECT_NEAR(CellArea(m, f), 1.0, 1e-14);
    EXPECT_EQ(m.cells[f].pressure, m.cells[0].pressure);
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    EXPECT_NEAR(std::hypot(c.x, c.y), a, 1e-14);
    EXPECT_EQ(m.bulges[e], 0.0);
  }
  EXPECT_LT(foamtest::MaxTangentImbalance(m), 1e-14); // 120 degrees everywhere
}

TEST(FoamGenerators, FreeHoneycombPatch)
{
  const Mesh m = Generate(NetworkKind::Honeycomb, Boundary::Free, 61);
  ASSERT_TRUE(Validate(m).Ok());
  const auto interior = foamtest::Sides(m, true);
  EXPECT_EQ(interior.P(6), 1.0);
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    // The boundary cells keep their area: the cut is replaced by an area-preserving arc.
    EXPECT_NEAR(CellArea(m, f), 1.0, 1e-12) << f;
  }
  // 61 = the centred hexagonal number 1 + 3*4*5: a regular hexagonal patch, 24 boundary cells.
  EXPECT_EQ(interior.cells, 37);
}

TEST(FoamGenerators, SymmetricDoubleBubble)
{
  Mesh m;
  std::string err;
  const double gamma = 0.00025, pg = 1.0;
  ASSERT_TRUE(MakeDoubleBubble(1.0, pg, gamma, m, &err)) << err;
  ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  // A = r^2 (2 pi/3 + sqrt(3)/4) with A = 1.
  const double r = 1.0 / std::sqrt(2 * Pi / 3 + std::sqrt(3.0) / 4);
  double length = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    length += ArcLength(m.bulges[e], std::hypot(c.x, c.y));
  }
  EXPECT_NEAR(length, (8 * Pi / 3 + std::sqrt(3.0)) * r, 1e-14);
  for (Index f = 0; f < 2; ++f)
  {
    EXPECT_EQ(m.Sides(f), 2);
    EXPECT_NEAR(CellArea(m, f), 1.0, 1e-14);
    // Pressures are stored as absolute values near pg = 1: half an ulp of 1 is their resolution.
    EXPECT_NEAR(m.cells[f].pressure - pg, 2 * gamma / r, 1.2e-16);
  }
  EXPECT_LT(foamtest::MaxTangentImbalance(m), 1e-14);
}

TEST(FoamGenerators, StraightenKeepsOnlyLensesCurved)
{
  // A relaxed random cluster (curved films, spread pressures): every film straight, every
  // pressure the ghost's, the targets kept; a double bubble (two lenses): its arcs stay, as two
  // straight films between the same junctions would enclose nothing.
  GeneratorOptions g;
  g.cells = 60;
  g.seed = 7;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(200, 0.05)).converged);
  std::vector<double> targets;
  bool curved = false;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    targets.push_back(m.cells[f].targetArea);
    ASSERT_TRUE(m.IsGhost(f) || m.Sides(f) > 2) << "this seed has a lens";
  }
  for (double t : m.bulges)
  {
    curved = curved || t != 0.0;
  }
  ASSERT_TRUE(curved);
  EXPECT_EQ(StraightenFilms(m), 0);
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  for (double t : m.bulges)
  {
    EXPECT_EQ(t, 0.0);
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    EXPECT_EQ(m.cells[f].pressure, m.cells[m.ghost].pressure);
    EXPECT_EQ(m.cells[f].targetArea, targets[f]);
  }
  Mesh d;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.00025, d, &err)) << err;
  const std::vector<double> arcs = d.bulges;
  EXPECT_EQ(StraightenFilms(d), 3);
  EXPECT_EQ(d.bulges, arcs);
  EXPECT_TRUE(Validate(d).Ok()) << Problems(Validate(d));
  EXPECT_EQ(d.cells[0].pressure, d.cells[d.ghost].pressure);
}

TEST(FoamGenerators, UnequalDoubleBubble)
{
  Mesh m;
  std::string err;
  const double gamma = 0.5;
  ASSERT_TRUE(MakeDoubleBubble(3.0, 1.0, gamma, m, &err)) << err;
  ASSERT_TRUE(Validate(m).Ok());
  EXPECT_NEAR(CellArea(m, 1) / CellArea(m, 0), 3.0, 1e-12);
  EXPECT_NEAR(CellArea(m, 0) + CellArea(m, 1), 2.0, 1e-12);
  EXPECT_LT(foamtest::MaxTangentImbalance(m), 1e-13);
  // Curvatures k = 2 sin(theta) / L; Laplace: k_middle = k_small - k_large, and the pressures
  // follow p - p_ghost = 2 gamma k.
  auto curvature = [&](Index e) {
    const Vec2 c = m.Chord(2 * e);
    return 2 * std::sin(std::abs(m.bulges[e])) / std::hypot(c.x, c.y);
  };
  const double kR = curvature(0), kM = curvature(1), kL = curvature(2);
  EXPECT_NEAR(kM, kL - kR, 1e-12);
  EXPECT_NEAR(m.cells[0].pressure - 1.0, 2 * gamma * kL, 1e-12);
  EXPECT_NEAR(m.cells[1].pressure - 1.0, 2 * gamma * kR, 1e-12);
  EXPECT_NEAR(m.cells[0].pressure - m.cells[1].pressure, 2 * gamma * kM, 1e-12);
}

TEST(FoamGenerators, TripleBubbleAndFlower)
{
  Mesh t;
  std::string err;
  ASSERT_TRUE(MakeTripleBubble(1.0, 0.00025, t, &err)) << err;
  ASSERT_TRUE(Validate(t).Ok());
  for (Index f = 0; f < 3; ++f)
  {
    EXPECT_EQ(t.Sides(f), 3);
    EXPECT_NEAR(CellArea(t, f), 1.0, 1e-14);
  }
  EXPECT_LT(foamtest::MaxTangentImbalance(t), 1e-14);
  for (int n : { 3, 5, 8, 40 })
  {
    Mesh m;
    ASSERT_TRUE(MakeFlower(n, 1.0, m, &err)) << err;
    ASSERT_TRUE(Validate(m).Ok());
    EXPECT_EQ(m.Sides(0), n);
    for (Index f = 0; f <= n; ++f)
    {
      EXPECT_NEAR(CellArea(m, f), 1.0, 1e-12);
      if (f > 0)
      {
        EXPECT_EQ(m.Sides(f), 4);
      }
    }
    ExpectEuler(m);
  }
}

TEST(FoamGenerators, ImpossibleOptionsAreRefused)
{
  auto refuse = [](GeneratorOptions o, const std::string& words) {
    Mesh m;
    std::string err;
    EXPECT_FALSE(GenerateNetwork(o, m, &err));
    EXPECT_NE(err.find(words), std::string::npos) << err;
  };
  GeneratorOptions o;
  o.cells = 1;
  refuse(o, "--cells");
  o = {};
  o.cells = MaxCells + 1;
  refuse(o, "--cells");
  o = {};
  o.lloyd = -1;
  refuse(o, "--lloyd");
  o = {};
  o.polydispersity = std::nan("");
  refuse(o, "--polydispersity");
  o = {};
  o.kind = NetworkKind::Double;
  o.boundary = Boundary::Periodic;
  refuse(o, "free boundary only");
  o = {};
  o.kind = NetworkKind::Honeycomb;
  o.boundary = Boundary::Periodic;
  o.cells = 13;
  refuse(o, "impossible");
  o = {};
  o.kind = NetworkKind::Flower;
  o.sides = 2;
  refuse(o, "--sides");
  o = {};
  o.gamma = -1.0;
  refuse(o, "--gamma");
}

TEST(FoamGenerators, TiledPeriodicEquilibriumStaysAnEquilibrium)
{
  GeneratorOptions g;
  g.boundary = Boundary::Periodic;
  g.cells = 150;
  g.seed = 9;
  g.lloyd = 2;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
  Mesh t;
  ASSERT_TRUE(TilePeriodic(m, 2, 3, t, &err)) << err;
  const ValidationReport v = Validate(t);
  ASSERT_TRUE(v.Ok()) << Problems(v);
  EXPECT_EQ(t.NumberOfCells(), 6 * m.NumberOfCells());
  EXPECT_EQ(t.NumberOfJunctions(), 6 * m.NumberOfJunctions());
  EXPECT_DOUBLE_EQ(t.lx, 2 * m.lx);
  EXPECT_DOUBLE_EQ(t.ly, 3 * m.ly);
  // Every equation of every copy holds as in the original: the residuals are the same and the
  // energy six times the original's.
  const SolveOptions o;
  const EquilibriumReport a = Measure(m, o), b = Measure(t, o);
  EXPECT_TRUE(b.converged) << b.ToString();
  EXPECT_NEAR(b.maxAreaError, a.maxAreaError, 1e-12);
  EXPECT_NEAR(b.maxAngleError, a.maxAngleError, 1e-9);
  EXPECT_NEAR(b.energy / (6 * a.energy), 1.0, 1e-12);
  // Ids stay unique; a free network is refused.
  std::set<std::int64_t> ids;
  for (const Cell& c : t.cells)
  {
    EXPECT_TRUE(ids.insert(c.id).second) << c.id;
  }
  Mesh d;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, 0.00025, d, &err));
  EXPECT_FALSE(TilePeriodic(d, 2, 2, t, &err));
  EXPECT_NE(err.find("periodic"), std::string::npos) << err;
}
