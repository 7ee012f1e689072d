// The global Newton equilibrium, both systems (the saddle point, the default, and
// Levenberg-Marquardt, the reference): exact cases, the same equilibrium as the paper's
// Gauss-Seidel and as each other, and 500-cell networks to 1e-9 in area and 1e-7 rad in angle.
#include "FoamEquilibrium.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Dense>

using namespace foam;
using foamtest::Problems;

namespace
{
constexpr double Gamma = 0.00025;
constexpr NewtonMethod Methods[2] = { NewtonMethod::SaddlePoint, NewtonMethod::LevenbergMarquardt };

NewtonOptions Options(NewtonMethod method, int iterations, double tDist = 0.0)
{
  NewtonOptions o = NewtonOptions::For(method);
  o.maxIterations = iterations;
  o.t1.distance = tDist;
  return o;
}

std::string Name(NewtonMethod m)
{
  return NewtonMethodName(m);
}

double Radius(const Mesh& m, Index e)
{
  const Vec2 c = m.Chord(2 * e);
  return std::hypot(c.x, c.y) / (2.0 * std::sin(std::abs(m.bulges[e])));
}
} // namespace

TEST(FoamNewton, DoubleBubbleThroughTheSemicircle)
{
  for (NewtonMethod method : Methods)
  {
    SCOPED_TRACE(Name(method));
    Mesh m;
    std::string err;
    ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
    m.junctions[0].pos.x += 0.03;
    m.bulges[0] = 1.2; // minor arcs: the equilibrium has 240-degree films
    m.bulges[2] = -1.2;
    const EquilibriumReport r = RelaxNewton(m, Options(method, 50));
    ASSERT_TRUE(r.converged) << r.ToString();
    const double r0 = 1.0 / std::sqrt(2 * Pi / 3 + std::sqrt(3.0) / 4);
    EXPECT_NEAR(Radius(m, 0) / r0, 1.0, 1e-9);
    EXPECT_NEAR(Radius(m, 2) / r0, 1.0, 1e-9);
    EXPECT_NEAR(m.bulges[0], 2 * Pi / 3, 1e-9);
    EXPECT_NEAR(m.bulges[1], 0.0, 1e-9);
    EXPECT_NEAR((m.cells[0].pressure - 1.0) / (2 * Gamma / r0), 1.0, 1e-9);
  }
}

TEST(FoamNewton, SameEquilibriumAsGaussSeidel)
{
  // The flower (straight start) relaxed by both solvers: same pressures and shape.
  Mesh a, b;
  std::string err;
  ASSERT_TRUE(MakeFlower(5, 1.0, a, &err)) << err;
  b = a;
  const EquilibriumReport ra = RelaxGaussSeidel(a, GaussSeidelOptions());
  ASSERT_TRUE(ra.converged) << ra.ToString();
  for (NewtonMethod method : Methods)
  {
    SCOPED_TRACE(Name(method));
    Mesh c = b;
    const EquilibriumReport rb = RelaxNewton(c, Options(method, 50));
    ASSERT_TRUE(rb.converged) << rb.ToString();
    for (Index f = 0; f < a.NumberOfCells(); ++f)
    {
      EXPECT_NEAR((a.cells[f].pressure - 1.0) / Gamma, (c.cells[f].pressure - 1.0) / Gamma, 1e-5) << f;
    }
    EXPECT_NEAR(ra.energy / rb.energy, 1.0, 1e-9);
  }
}

class NewtonNetwork : public ::testing::TestWithParam<std::tuple<Boundary, NewtonMethod>>
{
protected:
  Boundary B() const { return std::get<0>(this->GetParam()); }
  NewtonMethod M() const { return std::get<1>(this->GetParam()); }
};

TEST_P(NewtonNetwork, FiveHundredCellsToTolerance)
{
  // Starts where no film has to vanish (T1 during relaxation is not reliable yet): a free
  // hexagonal patch of 469 cells with target areas spread by 20%, and a Lloyd-relaxed periodic
  // foam of 500 cells with target areas spread by 10%.
  GeneratorOptions g;
  g.boundary = this->B();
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
  const NewtonOptions o = Options(this->M(), 60); // 1e-9 relative area, 1e-7 rad
  const EquilibriumReport r = RelaxNewton(m, o);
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
  ::testing::Combine(::testing::Values(Boundary::Free, Boundary::Periodic),
    ::testing::Values(NewtonMethod::SaddlePoint, NewtonMethod::LevenbergMarquardt)),
  [](const ::testing::TestParamInfo<std::tuple<Boundary, NewtonMethod>>& p) {
    std::string name = std::string(BoundaryName(std::get<0>(p.param))) + "_" +
      NewtonMethodName(std::get<1>(p.param));
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  });



TEST_P(NewtonNetwork, RawVoronoiWithT1Flips)
{
  // A raw Poisson-Voronoi start has films that must vanish on the way: T1 flips them. Steps that
  // would make a cell's boundary loop are refused, so the end state is a foam.
  GeneratorOptions g;
  g.boundary = this->B();
  g.cells = 500;
  g.seed = 1;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  const NewtonOptions o = Options(this->M(), 150, 0.05);
  const EquilibriumReport r = RelaxNewton(m, o);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_GT(r.t1Flips, 0);
  // Flip-backs are rare and counted (a film flips back at most once, then stays).
  EXPECT_LE(10 * r.t1FlipBacks, r.t1Flips) << r.ToString();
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
  SolveOptions o;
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

using foamtest::JunctionDistanceModuloRigidMotion;

TEST_P(NewtonNetwork, PerturbedEquilibriumReturns)
{
  // Relax, push every junction by up to 0.01 and every pressure by up to gamma, straighten the
  // films, relax again: the same equilibrium (up to a rigid motion and, periodic, the gauge).
  GeneratorOptions g;
  g.boundary = this->B();
  g.seed = 5;
  g.lloyd = 10;
  g.cells = 200;
  g.polydispersity = 0.15;
  Mesh a;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, a, &err)) << err;
  const NewtonOptions o = Options(this->M(), 60);
  const EquilibriumReport ra = RelaxNewton(a, o);
  ASSERT_TRUE(ra.converged) << ra.ToString();
  Mesh b = a;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& j : b.junctions)
  {
    j.pos.x += 0.01 * u(random);
    j.pos.y += 0.01 * u(random);
  }
  for (Index f = 0; f < b.NumberOfFaces(); ++f)
  {
    if (!b.IsGhost(f))
    {
      b.cells[f].pressure += o.gamma * u(random);
    }
  }
  std::fill(b.bulges.begin(), b.bulges.end(), 0.0);
  ASSERT_FALSE(Measure(b, o).converged);
  const EquilibriumReport rb = RelaxNewton(b, o);
  ASSERT_TRUE(rb.converged) << rb.ToString();
  EXPECT_EQ(rb.t1Flips, 0);
  EXPECT_NEAR(rb.energy / ra.energy, 1.0, 1e-9);
  EXPECT_LT(JunctionDistanceModuloRigidMotion(a, b), 1e-6);
  // Pressures: the ghost fixes them (free); periodic, only differences count.
  double meanA = 0.0, meanB = 0.0;
  for (Index f = 0; f < a.NumberOfCells(); ++f)
  {
    meanA += a.cells[f].pressure / a.NumberOfCells();
    meanB += b.cells[f].pressure / b.NumberOfCells();
  }
  if (!a.IsPeriodic())
  {
    meanA = meanB = 0.0;
  }
  for (Index f = 0; f < a.NumberOfCells(); ++f)
  {
    EXPECT_NEAR((a.cells[f].pressure - meanA) / o.gamma, (b.cells[f].pressure - meanB) / o.gamma, 1e-6)
      << f;
  }
}

TEST(FoamNewton, ImpossibleArcsAndCrossingFilmsEndCleanly)
{
  // Locally ill-defined starts: both solvers end converged (and valid) or with a failure that
  // names a place; never NaN.
  std::vector<std::pair<std::string, Mesh>> cases;
  std::string err;
  {
    Mesh m; // pressures no arc on the chord can carry (|k L / 2| = 40), bulges near a full circle
    ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
    m.cells[0].pressure = 1.0 + 100 * Gamma;
    m.bulges[0] = 3.1;
    m.bulges[1] = -3.0;
    cases.emplace_back("impossible arcs", m);
  }
  {
    Mesh m; // a junction pushed across the films of its neighbours
    ASSERT_TRUE(MakeFlower(6, 1.0, m, &err)) << err;
    const Vec2 p = m.junctions[0].pos;
    const Vec2 q = m.junctions[m.Dest(m.junctions[0].halfEdge)].pos;
    m.junctions[0].pos = p + 2.5 * (q - p);
    cases.emplace_back("crossing films", m);
  }
  {
    Mesh m; // a collapsed film: two junctions on the same spot
    ASSERT_TRUE(MakeFlower(5, 1.0, m, &err)) << err;
    m.junctions[0].pos = m.junctions[m.Dest(m.junctions[0].halfEdge)].pos;
    cases.emplace_back("zero-length film", m);
  }
  {
    Mesh m;
    ASSERT_TRUE(MakeFlower(5, 1.0, m, &err)) << err;
    m.junctions[2].pos.x = std::nan("");
    cases.emplace_back("NaN position", m);
  }
  for (auto& [name, start] : cases)
  {
    for (int solver = 0; solver < 3; ++solver)
    {
      const std::string which = solver == 0 ? " (Gauss-Seidel)" : (" (" + Name(Methods[solver - 1]) + ")");
      SCOPED_TRACE(name + which);
      Mesh m = start;
      GaussSeidelOptions paper;
      paper.maxSweeps = 300;
      const EquilibriumReport r = solver == 0 ? RelaxGaussSeidel(m, paper)
                                              : RelaxNewton(m, Options(Methods[solver - 1], 100, 0.05));
      EXPECT_TRUE(r.converged || !r.failure.empty()) << r.ToString();
      for (double x : { r.maxAreaError, r.meanAreaError, r.maxAngleError, r.meanAngleError,
             r.maxLaplaceError, r.energy })
      {
        EXPECT_FALSE(std::isnan(x)) << r.ToString();
      }
      if (r.converged)
      {
        EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
      }
      else
      {
        EXPECT_NE(r.failure.find("junction "), std::string::npos) << r.failure; // names the place
      }
      if (name != "NaN position")
      {
        for (const auto& j : m.junctions)
        {
          EXPECT_TRUE(std::isfinite(j.pos.x) && std::isfinite(j.pos.y));
        }
        for (double t : m.bulges)
        {
          EXPECT_TRUE(std::isfinite(t));
        }
      }
      std::cout << name << which << ": " << r.failure << "\n";
    }
  }
}

TEST(FoamNewton, RawFreeClustersOfManySeedsRelax)
{
  // Before the generator capped its boundary arcs at 120 degrees, 3 of these 20 did not relax
  // (a boundary cell folded over its neighbours).
  for (NewtonMethod method : Methods)
  {
    SCOPED_TRACE(Name(method));
    int failed = 0;
    std::string which;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
      GeneratorOptions g;
      g.cells = 80;
      g.seed = seed;
      Mesh m;
      std::string err;
      ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
      const EquilibriumReport r = RelaxNewton(m, Options(method, 200, 0.05));
      if (!r.converged || !Validate(m).Ok())
      {
        ++failed;
        which += " " + std::to_string(seed) + ": " + r.failure;
      }
    }
    EXPECT_EQ(failed, 0) << which;
  }
}

TEST(FoamNewton, ClosedFormJacobianMatchesDifferences)
{
  // On raw and relaxed networks, free and periodic, with curved films: every entry of the
  // closed-form Jacobian agrees with central differences to their truncation error.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    for (bool relaxed : { false, true })
    {
      SCOPED_TRACE(std::string(BoundaryName(b)) + (relaxed ? ", relaxed" : ", raw"));
      GeneratorOptions g;
      g.boundary = b;
      g.cells = 120;
      g.seed = 8;
      Mesh m;
      std::string err;
      ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
      const NewtonOptions o = Options(NewtonMethod::LevenbergMarquardt, 100, 0.05);
      if (relaxed)
      {
        ASSERT_TRUE(RelaxNewton(m, o).converged);
      }
      else
      {
        std::mt19937_64 random(2);
        std::uniform_real_distribution<double> u(-0.4, 0.4);
        for (double& t : m.bulges)
        {
          t = u(random); // curved films, and pressures that do not match them
        }
        for (Cell& c : m.cells)
        {
          c.pressure += o.gamma * u(random);
        }
      }
      Eigen::SparseMatrix<double> A, D;
      NewtonJacobians(m, o.gamma, A, D);
      const Eigen::MatrixXd diff = Eigen::MatrixXd(A) - Eigen::MatrixXd(D);
      const double scale = Eigen::MatrixXd(D).cwiseAbs().maxCoeff();
      EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-6 * scale);
      EXPECT_GT(A.nonZeros(), 0);
    }
  }
}

TEST(FoamNewton, ClosedFormAndDifferenceJacobiansReachTheSameEquilibrium)
{
  GeneratorOptions g;
  g.cells = 200;
  g.seed = 4;
  g.lloyd = 3;
  g.polydispersity = 0.1;
  Mesh a;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, a, &err)) << err;
  Mesh b = a;
  NewtonOptions o = Options(NewtonMethod::LevenbergMarquardt, 60);
  const EquilibriumReport ra = RelaxNewton(a, o);
  o.closedFormJacobian = false;
  const EquilibriumReport rb = RelaxNewton(b, o);
  ASSERT_TRUE(ra.converged) << ra.ToString();
  ASSERT_TRUE(rb.converged) << rb.ToString();
  EXPECT_NEAR(ra.energy / rb.energy, 1.0, 1e-10);
  EXPECT_LT(JunctionDistanceModuloRigidMotion(a, b), 1e-7);
  std::cout << "closed form: " << ra.sweeps << " iterations, " << ra.seconds << " s; differences: "
            << rb.sweeps << " iterations, " << rb.seconds << " s\n";
}

namespace
{
/** A cell of n sides ringed by n four-sided petals (a regular n-gon of unit sides and a ring one
 *  unit wide), straight films, target areas the areas: valid, far from equilibrium, and with
 *  one area row that couples 3n unknowns. */
Mesh RingedCell(int n)
{
  const double r = n / (2.0 * Pi);
  MeshBuilder b(Boundary::Free);
  std::vector<Index> inner(n), outer(n), ring(n), rim(n), spoke(n);
  for (int k = 0; k < n; ++k)
  {
    const double a = 2.0 * Pi * k / n, c = 2.0 * Pi * (k + 0.5) / n;
    inner[k] = b.AddJunction({ r * std::cos(a), r * std::sin(a) });
    outer[k] = b.AddJunction({ (r + 1.0) * std::cos(c), (r + 1.0) * std::sin(c) });
  }
  for (int k = 0; k < n; ++k)
  {
    ring[k] = b.AddFilm(inner[k], inner[(k + 1) % n]);
    rim[k] = b.AddFilm(outer[k], outer[(k + 1) % n]);
    spoke[k] = b.AddFilm(inner[k], outer[(k + n - 1) % n]); // inner k to outer k - 1
  }
  std::vector<Index> centre;
  for (int k = 0; k < n; ++k)
  {
    centre.push_back(2 * ring[k]);
  }
  b.AddCell(centre, 1.0, 1.0, 0);
  for (int k = 0; k < n; ++k)
  {
    // inner k+1 -> inner k -> outer k-1 -> outer k -> inner k+1
    b.AddCell({ 2 * ring[k] + 1, 2 * spoke[k], 2 * rim[(k + n - 1) % n], 2 * spoke[(k + 1) % n] + 1 },
      1.0, 1.0, k + 1);
  }
  Mesh m;
  std::string err;
  EXPECT_TRUE(b.Build(m, &err)) << err;
  EXPECT_EQ(SetTargetAreasToAreas(m), None);
  return m;
}
} // namespace

TEST(FoamNewton, ACellOfVeryManySidesEndsInsteadOfFormingDenseNormalEquations)
{
  // Levenberg-Marquardt's J^T J holds the area row of a cell of n sides as a dense block of 3n
  // unknowns: (3n)^3 / 3 operations for one factorization. Over a limit it is refused before
  // J^T J is formed; as the saddle point's fallback, the saddle point's state and report stay.
  Mesh m = RingedCell(300);
  ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  const double widest = 3.0 * 300;
  NewtonOptions lm = foamtest::Newton(50, 0.0, NewtonMethod::LevenbergMarquardt);
  lm.maxFactorFlops = 0.5 * widest * widest * widest / 3.0;
  Mesh a = m;
  const EquilibriumReport refused = RelaxNewton(a, lm);
  EXPECT_FALSE(refused.converged);
  EXPECT_TRUE(refused.stoppedByLimit);
  EXPECT_EQ(refused.sweeps, 0);
  EXPECT_NE(refused.failure.find("a cell of very many sides"), std::string::npos) << refused.failure;
  EXPECT_TRUE(SameNetwork(a, m, nullptr)) << "refused before any step";
  // Above the limit, the same solver relaxes it.
  lm.maxFactorFlops = 4.0 * widest * widest * widest / 3.0;
  Mesh c = m;
  const EquilibriumReport solved = RelaxNewton(c, lm);
  EXPECT_TRUE(solved.converged) << solved.failure;
  // The saddle point, stopped early, with a fallback that may not factorize it.
  NewtonOptions sp = foamtest::Newton(3);
  sp.maxFactorFlops = lm.maxFactorFlops / 8.0;
  Mesh d = m;
  const EquilibriumReport first = RelaxNewton(d, sp);
  EXPECT_FALSE(first.converged);
  EXPECT_FALSE(first.fallback);
  EXPECT_EQ(first.sweeps, 3);
  EXPECT_NE(first.failure.find("Levenberg-Marquardt not attempted"), std::string::npos) << first.failure;
  EXPECT_FALSE(SameNetwork(d, m, nullptr)) << "the saddle point's state, not the start";
  EXPECT_TRUE(Validate(d).Ok()) << Problems(Validate(d));
}
