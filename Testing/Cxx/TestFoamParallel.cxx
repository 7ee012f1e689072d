// The parallel solvers: the junction colouring of the coloured (red-black) Gauss-Seidel, the
// same equilibrium from the paper's Gauss-Seidel, its coloured variant and Newton on the
// reference cases and random networks, and results that do not depend on the number of threads.
#include "FoamEquilibrium.h"
#include "FoamGenerators.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <iostream>
#include <set>

using namespace foam;
using foamtest::JunctionDistanceModuloRigidMotion;

namespace
{
constexpr double Gamma = 0.00025;

Mesh Voronoi(Boundary b, long long cells, std::uint64_t seed, int lloyd = 0)
{
  GeneratorOptions g;
  g.boundary = b;
  g.cells = cells;
  g.seed = seed;
  g.lloyd = lloyd;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(g, m, &err)) << err;
  return m;
}

/** Relaxed by Newton, then every target area changed by up to 2%: a state near equilibrium. */
Mesh NearEquilibrium(Boundary b, long long cells, std::uint64_t seed)
{
  Mesh m = Voronoi(b, cells, seed, 3);
  const EquilibriumReport r = RelaxNewton(m, foamtest::Newton(200, 0.05));
  EXPECT_TRUE(r.converged) << r.ToString();
  ApplyPolydispersity(m, 0.02, seed + 100);
  return m;
}

/** Both equilibria agree: energies, pressures (relative to the ghost or the mean), positions. */
void ExpectSameEquilibrium(const Mesh& a, const Mesh& b, double positionTolerance)
{
  const SolveOptions o;
  EXPECT_NEAR(Measure(a, o).energy / Measure(b, o).energy, 1.0, 1e-9);
  double meanA = 0.0, meanB = 0.0;
  if (a.IsPeriodic())
  {
    for (Index f = 0; f < a.NumberOfFaces(); ++f)
    {
      meanA += a.cells[f].pressure / a.NumberOfFaces();
      meanB += b.cells[f].pressure / b.NumberOfFaces();
    }
  }
  for (Index f = 0; f < a.NumberOfFaces(); ++f)
  {
    EXPECT_NEAR((a.cells[f].pressure - meanA) / Gamma, (b.cells[f].pressure - meanB) / Gamma, 1e-5)
      << "cell " << f;
  }
  EXPECT_LT(JunctionDistanceModuloRigidMotion(a, b), positionTolerance);
}
} // namespace

TEST(FoamParallel, ColoursAreIndependentSetsCoveringEveryJunction)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    const Mesh m = Voronoi(b, 1000, 7);
    const std::vector<std::vector<Index>> colours = ColourJunctions(m);
    std::vector<int> colourOf(m.NumberOfJunctions(), -1);
    for (std::size_t c = 0; c < colours.size(); ++c)
    {
      for (Index v : colours[c])
      {
        ASSERT_EQ(colourOf[v], -1) << "junction " << v << " in two colours";
        colourOf[v] = static_cast<int>(c);
      }
    }
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      ASSERT_GE(colourOf[v], 0) << "junction " << v << " has no colour";
    }
    // No real cell has two corners of one colour.
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (m.IsGhost(f))
      {
        continue;
      }
      std::set<int> seen;
      for (Index h : m.FaceHalfEdges(f))
      {
        EXPECT_TRUE(seen.insert(colourOf[m.Origin(h)]).second)
          << "cell " << f << " has two corners of colour " << colourOf[m.Origin(h)];
      }
    }
    // A cell has at most ~12 corners: greedy colouring needs few more colours than that.
    EXPECT_LE(colours.size(), 20u);
    EXPECT_GE(colours.size(), 3u);
  }
}

TEST(FoamParallel, ThreeSolversSameEquilibriumOnTheReferenceCases)
{
  std::vector<Mesh> cases(5);
  std::string err;
  ASSERT_TRUE(MakeFlower(5, 1.0, cases[0], &err)) << err;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, Gamma, cases[1], &err)) << err;
  cases[1].junctions[0].pos.x += 0.02;
  ASSERT_TRUE(MakeTripleBubble(1.0, Gamma, cases[2], &err)) << err;
  cases[2].junctions[1].pos.y += 0.02;
  ASSERT_TRUE(MakePeriodicHoneycomb(4, 4, cases[3], &err)) << err;
  ApplyPolydispersity(cases[3], 0.02, 3);
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, cases[4], &err)) << err; // the symmetric one
  cases[4].junctions[1].pos.y += 0.03;
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE("case " + std::to_string(k));
    Mesh gs = cases[k], coloured = cases[k], newton = cases[k];
    GaussSeidelOptions o;
    const EquilibriumReport a = RelaxGaussSeidel(gs, o);
    o.coloured = true;
    const EquilibriumReport b = RelaxGaussSeidel(coloured, o);
    const EquilibriumReport c = RelaxNewton(newton, foamtest::Newton(100));
    ASSERT_TRUE(a.converged) << a.ToString();
    ASSERT_TRUE(b.converged) << b.ToString();
    ASSERT_TRUE(c.converged) << c.ToString();
    ExpectSameEquilibrium(gs, coloured, 1e-6);
    ExpectSameEquilibrium(gs, newton, 1e-6);
    std::cout << "case " << k << ": Gauss-Seidel " << a.sweeps << " sweeps " << a.seconds
              << " s, coloured " << b.sweeps << " sweeps " << b.seconds << " s, Newton " << c.sweeps
              << " iterations " << c.seconds << " s\n";
  }
}

TEST(FoamParallel, ThreeSolversSameEquilibriumOnRandomNetworks)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(b == Boundary::Free ? "free" : "periodic");
    const Mesh start = NearEquilibrium(b, 20, 11);
    Mesh gs = start, coloured = start, newton = start;
    GaussSeidelOptions o;
    const EquilibriumReport ra = RelaxGaussSeidel(gs, o);
    o.coloured = true;
    const EquilibriumReport rb = RelaxGaussSeidel(coloured, o);
    const EquilibriumReport rc = RelaxNewton(newton, foamtest::Newton(100)); // no T1: the same topology
    ASSERT_TRUE(ra.converged) << ra.ToString();
    ASSERT_TRUE(rb.converged) << rb.ToString();
    ASSERT_TRUE(rc.converged) << rc.ToString();
    ExpectSameEquilibrium(gs, coloured, 1e-6);
    ExpectSameEquilibrium(gs, newton, 1e-6);
    std::cout << "Gauss-Seidel " << ra.sweeps << " sweeps " << ra.seconds << " s, coloured "
              << rb.sweeps << " sweeps " << rb.seconds << " s, Newton " << rc.sweeps
              << " iterations " << rc.seconds << " s\n";
  }
}

TEST(FoamParallel, ResultsDoNotDependOnTheNumberOfThreads)
{
  // Above the size at which the Newton solver assembles in parallel (20,000 unknowns) and with
  // colours of more than 64 junctions: each thread count must give the same bits.
  const int saved = omp_get_max_threads();
  const Mesh start = Voronoi(Boundary::Periodic, 2600, 5);
  for (NewtonMethod method : { NewtonMethod::SaddlePoint, NewtonMethod::LevenbergMarquardt })
  {
    SCOPED_TRACE(NewtonMethodName(method));
    Mesh newton[2], coloured[2];
    EquilibriumReport rn[2], rc[2];
    for (int t = 0; t < 2; ++t)
    {
      omp_set_num_threads(t + 1);
      newton[t] = start;
      rn[t] = RelaxNewton(newton[t], foamtest::Newton(6, 0.05, method));
      GaussSeidelOptions o;
      o.coloured = true;
      o.maxSweeps = 3;
      coloured[t] = start;
      rc[t] = RelaxGaussSeidel(coloured[t], o);
    }
    omp_set_num_threads(saved);
    std::string why;
    EXPECT_TRUE(SameNetwork(newton[0], newton[1], &why)) << why;
    EXPECT_TRUE(SameNetwork(coloured[0], coloured[1], &why)) << why;
    EXPECT_EQ(rn[0].t1Flips, rn[1].t1Flips);
    EXPECT_EQ(rn[0].maxAngleError, rn[1].maxAngleError);
    EXPECT_EQ(rc[0].maxAngleError, rc[1].maxAngleError);
    // And the runs did move the network (a comparison of two untouched copies proves nothing).
    EXPECT_FALSE(SameNetwork(start, newton[0]));
    EXPECT_FALSE(SameNetwork(start, coloured[0]));
  }
}
