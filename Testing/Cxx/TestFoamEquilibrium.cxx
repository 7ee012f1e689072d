// The paper's Gauss-Seidel equilibrium on the exact cases of FOAM-PHYSICS.md.
#include "FoamEquilibrium.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace foam;

namespace
{
constexpr double Gamma = 0.00025;

GaussSeidelOptions Options()
{
  GaussSeidelOptions o;
  o.gamma = Gamma;
  o.maxSweeps = 2000;
  return o;
}

double Radius(const Mesh& m, Index e)
{
  const Vec2 c = m.Chord(2 * e);
  return std::hypot(c.x, c.y) / (2.0 * std::sin(std::abs(m.bulges[e])));
}

/**
 * How far two pressures may differ at convergence: the Laplace residual sin(theta) - k L / 2 is
 * below the angle tolerance, so a pressure difference is known to 4 gamma tol / L.
 */
double PressureResolution(const Mesh& m, const SolveOptions& o)
{
  double shortest = 1e300;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    shortest = std::min(shortest, std::hypot(c.x, c.y));
  }
  return 4.0 * o.gamma * o.angleTolerance / shortest;
}

double TotalLength(const Mesh& m)
{
  double s = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    s += ArcLength(m.bulges[e], std::hypot(c.x, c.y));
  }
  return s;
}
} // namespace

TEST(FoamEquilibrium, HoneycombIsAlreadyExact)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakePeriodicHoneycomb(6, 6, m, &err)) << err;
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  EXPECT_TRUE(r.converged) << r.ToString();
  EXPECT_EQ(r.sweeps, 0);
  EXPECT_LT(r.maxAngleError, 1e-12);
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    EXPECT_EQ(m.bulges[e], 0.0);
  }
}

TEST(FoamEquilibrium, SymmetricDoubleBubbleFromAPerturbedStart)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
  m.junctions[0].pos.x += 0.03;
  m.junctions[1].pos.y -= 0.02;
  m.cells[0].pressure = 1.0 + 0.5 * (m.cells[0].pressure - 1.0);
  m.bulges[0] *= 0.9;
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_TRUE(Validate(m).Ok());
  // FOAM-PHYSICS.md: A = r^2 (2 pi/3 + sqrt(3)/4), p - p_ghost = 2 gamma / r, straight middle
  // film, total film length (8 pi/3 + sqrt(3)) r.
  const double r0 = 1.0 / std::sqrt(2 * Pi / 3 + std::sqrt(3.0) / 4);
  EXPECT_NEAR(Radius(m, 0) / r0, 1.0, 1e-9);
  EXPECT_NEAR(Radius(m, 2) / r0, 1.0, 1e-9);
  EXPECT_NEAR(m.bulges[1], 0.0, 1e-9);
  EXPECT_NEAR(TotalLength(m) / ((8 * Pi / 3 + std::sqrt(3.0)) * r0), 1.0, 1e-9);
  for (Index f = 0; f < 2; ++f)
  {
    EXPECT_NEAR(CellArea(m, f), 1.0, 1e-9);
    EXPECT_NEAR((m.cells[f].pressure - 1.0) / (2 * Gamma / r0), 1.0, 1e-9);
  }
}

TEST(FoamEquilibrium, ReportsCountNewtonIterationsAndGaussSeidelSweeps)
{
  Mesh a, b;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, a, &err)) << err;
  a.junctions[0].pos.x += 0.03;
  b = a;
  const std::string gs = RelaxGaussSeidel(a, Options()).ToString();
  EXPECT_NE(gs.find(" sweeps in "), std::string::npos) << gs;
  EXPECT_EQ(gs.find(" iterations in "), std::string::npos) << gs;
  const std::string newton = RelaxNewton(b, foamtest::Newton(50)).ToString();
  EXPECT_NE(newton.find(" iterations in "), std::string::npos) << newton;
  EXPECT_EQ(newton.find("sweeps"), std::string::npos) << newton;
}

TEST(FoamEquilibrium, UnequalDoubleBubbleReturnsToItsAnalyticGeometry)
{
  Mesh exact;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(2.5, 1.0, Gamma, exact, &err)) << err;
  Mesh m = exact;
  m.junctions[1].pos.x -= 0.04;
  m.cells[1].pressure = 1.0;
  m.bulges[1] = 0.0;
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  ASSERT_TRUE(r.converged) << r.ToString();
  // The construction is unique up to a rigid motion: compare the radii, which are invariant.
  for (Index e = 0; e < 3; ++e)
  {
    EXPECT_NEAR(Radius(m, e) / Radius(exact, e), 1.0, 1e-9) << e;
  }
  // The middle film's curvature is the difference of the outer ones.
  EXPECT_NEAR(1.0 / Radius(m, 1), 1.0 / Radius(m, 2) - 1.0 / Radius(m, 0), 1e-9);
}

TEST(FoamEquilibrium, BulgesPassThroughTheSemicircle)
{
  // Start the double bubble's outer films as minor arcs (bulge 1.2 < pi/2): at equilibrium they
  // turn by 240 degrees (bulge 2 pi/3), past the semicircle.
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
  m.bulges[0] = 1.2;
  m.bulges[2] = -1.2;
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_NEAR(m.bulges[0], 2 * Pi / 3, 1e-9);
  EXPECT_NEAR(m.bulges[2], -2 * Pi / 3, 1e-9);
}

TEST(FoamEquilibrium, TripleBubbleAndFlowerKeepTheirSymmetry)
{
  Mesh t;
  std::string err;
  ASSERT_TRUE(MakeTripleBubble(1.0, Gamma, t, &err)) << err;
  t.junctions[0].pos = { 0.02, -0.01 };
  const EquilibriumReport rt = RelaxGaussSeidel(t, Options());
  ASSERT_TRUE(rt.converged) << rt.ToString();
  for (Index f = 0; f < 3; ++f)
  {
    EXPECT_NEAR(t.cells[f].pressure, t.cells[0].pressure, 2 * PressureResolution(t, Options()));
    EXPECT_NEAR(TurningResidual(t, f, Gamma) / Gamma, 0.0, 1e-7);
  }
  Mesh m;
  ASSERT_TRUE(MakeFlower(5, 1.0, m, &err)) << err; // straight films: not an equilibrium
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  ASSERT_TRUE(r.converged) << r.ToString();
  for (Index f = 1; f <= 5; ++f)
  {
    EXPECT_NEAR(m.cells[f].pressure, m.cells[1].pressure, 2 * PressureResolution(m, Options())) << f;
    EXPECT_NEAR(TurningResidual(m, f, Gamma) / Gamma, 0.0, 1e-6) << f;
  }
  EXPECT_NEAR(TurningResidual(m, 0, Gamma) / Gamma, 0.0, 1e-6);
  EXPECT_GT(m.cells[0].pressure, m.cells[1].pressure); // a pentagon: n < 6, higher pressure
}

TEST(FoamEquilibrium, PeriodicTargetsMustFillTheRectangle)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakePeriodicHoneycomb(4, 4, m, &err)) << err;
  m.cells[0].targetArea *= 1.1;
  const EquilibriumReport r = RelaxGaussSeidel(m, Options());
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.failure.find("add up to"), std::string::npos) << r.failure;
}
