// The global Newton (Levenberg-Marquardt) equilibrium: exact cases, the same equilibrium as the
// paper's Gauss-Seidel, and 500-cell networks to 1e-9 in area and 1e-7 rad in angle.
#include "FoamEquilibrium.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace foam;
using foamtest::Problems;

namespace
{
constexpr double Gamma = 0.00025;

double Radius(const Mesh& m, Index e)
{
  const Vec2 c = m.Chord(2 * e);
  return std::hypot(c.x, c.y) / (2.0 * std::sin(std::abs(m.bulges[e])));
}
} // namespace

TEST(FoamNewton, DoubleBubbleThroughTheSemicircle)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
  m.junctions[0].pos.x += 0.03;
  m.bulges[0] = 1.2; // minor arcs: the equilibrium has 240-degree films
  m.bulges[2] = -1.2;
  EquilibriumOptions o;
  const EquilibriumReport r = RelaxNewton(m, o, 50);
  ASSERT_TRUE(r.converged) << r.ToString();
  const double r0 = 1.0 / std::sqrt(2 * Pi / 3 + std::sqrt(3.0) / 4);
  EXPECT_NEAR(Radius(m, 0) / r0, 1.0, 1e-9);
  EXPECT_NEAR(Radius(m, 2) / r0, 1.0, 1e-9);
  EXPECT_NEAR(m.bulges[0], 2 * Pi / 3, 1e-9);
  EXPECT_NEAR(m.bulges[1], 0.0, 1e-9);
  EXPECT_NEAR((m.cells[0].pressure - 1.0) / (2 * Gamma / r0), 1.0, 1e-9);
}

TEST(FoamNewton, SameEquilibriumAsGaussSeidel)
{
  // The flower (straight start) relaxed by both solvers: same pressures and shape.
  Mesh a, b;
  std::string err;
  ASSERT_TRUE(MakeFlower(5, 1.0, a, &err)) << err;
  b = a;
  EquilibriumOptions o;
  const EquilibriumReport ra = RelaxGaussSeidel(a, o);
  const EquilibriumReport rb = RelaxNewton(b, o, 50);
  ASSERT_TRUE(ra.converged) << ra.ToString();
  ASSERT_TRUE(rb.converged) << rb.ToString();
  for (Index f = 0; f < a.NumberOfCells(); ++f)
  {
    EXPECT_NEAR((a.cells[f].pressure - 1.0) / Gamma, (b.cells[f].pressure - 1.0) / Gamma, 1e-5) << f;
  }
  EXPECT_NEAR(ra.energy / rb.energy, 1.0, 1e-9);
}

class NewtonNetwork : public ::testing::TestWithParam<Boundary>
{
};

TEST_P(NewtonNetwork, FiveHundredCellsToTolerance)
{
  // Starts where no film has to vanish (T1 during relaxation is not reliable yet): a free
  // hexagonal patch of 469 cells with target areas spread by 20%, and a Lloyd-relaxed periodic
  // foam of 500 cells with target areas spread by 10%.
  GeneratorOptions g;
  g.boundary = GetParam();
  g.seed = 3;
  if (g.boundary == Boundary::Free)
  {
    g.kind = NetworkKind::Honeycomb;
    g.cells = 469;
    g.polydispersity = 0.2;
  }
  else
  {
    g.cells = 500;
    g.lloyd = 10;
    g.polydispersity = 0.1;
  }
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  EquilibriumOptions o; // 1e-9 relative area, 1e-7 rad
  const EquilibriumReport r = RelaxNewton(m, o, 60);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_LE(r.maxAreaError, 1e-9);
  EXPECT_LE(r.maxAngleError * Pi / 180.0, 1e-7);
  // The turning identity holds for every cell, to the order of the tolerances.
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      EXPECT_NEAR(TurningResidual(m, f, o.gamma) / o.gamma, 0.0, 1e-5) << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Boundaries, NewtonNetwork,
  ::testing::Values(Boundary::Free, Boundary::Periodic),
  [](const ::testing::TestParamInfo<Boundary>& p) { return std::string(BoundaryName(p.param)); });



TEST_P(NewtonNetwork, RawVoronoiWithT1Flips)
{
  // A raw Poisson-Voronoi start has films that must vanish on the way: T1 flips them. Steps that
  // would make a cell's boundary loop are refused, so the end state is a foam.
  GeneratorOptions g;
  g.boundary = GetParam();
  g.cells = 500;
  g.seed = 1;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  EquilibriumOptions o;
  o.t1Distance = 0.05;
  const EquilibriumReport r = RelaxNewton(m, o, 150);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_GT(r.t1Flips, 0);
  EXPECT_EQ(m.NumberOfCells(), 500);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      EXPECT_NEAR(CellArea(m, f) / m.cells[f].targetArea, 1.0, 1e-9) << f;
      EXPECT_NEAR(TurningResidual(m, f, o.gamma) / o.gamma, 0.0, 1e-5) << f;
    }
  }
  double a[3];
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    JunctionAngles(m, v, a);
    for (double x : a)
    {
      EXPECT_NEAR(x, 2 * Pi / 3, 1e-7) << v;
    }
  }
  if (m.IsPeriodic())
  {
    const foamtest::SideStats s = foamtest::Sides(m);
    EXPECT_EQ(s.sumN, 6 * s.cells); // Euler after every flip
  }
}

TEST(FoamNewton, TurningIdentityIsPartOfTheReport)
{
  // Converged states must also meet the turning identity (a cell whose boundary winds twice can
  // meet the area, angle and Laplace equations; it is off by 4 pi there).
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
  EquilibriumOptions o;
  EquilibriumReport r = Measure(m, o);
  EXPECT_TRUE(r.converged) << r.ToString();
  EXPECT_LT(r.maxTurningError, 1e-9);
  m.cells[1].pressure += 1e-4;
  r = Measure(m, o);
  double worst = 0.0;
  for (Index f = 0; f < 2; ++f)
  {
    worst = std::max(worst, std::abs(TurningResidual(m, f, Gamma)) / (2 * Gamma));
  }
  EXPECT_DOUBLE_EQ(r.maxTurningError, worst);
  EXPECT_FALSE(r.converged);
}
