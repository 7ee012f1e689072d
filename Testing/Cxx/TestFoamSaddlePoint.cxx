// The saddle-point Newton solver: its Lagrangian pieces against differences, stationarity at an
// equilibrium, the same equilibria as Levenberg-Marquardt, the inertia of a stable foam and of a
// known saddle, batch T1 flips without flip-flop; the linear-solver back-ends; T1 undo.
#include "FoamEquations.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamLinearSolver.h"
#include "FoamNewton.h"
#include "FoamNewtonSystem.h"
#include "FoamT1Policy.h"
#include "FoamTestUtilities.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace foam;
using foamtest::JunctionDistanceModuloRigidMotion;
using foamtest::Problems;

namespace
{
constexpr double Gamma = 0.00025;

Mesh Voronoi(Boundary b, long long cells, std::uint64_t seed, int lloyd = 0, double spread = 0.0)
{
  GeneratorOptions g;
  g.boundary = b;
  g.cells = cells;
  g.seed = seed;
  g.lloyd = lloyd;
  g.polydispersity = spread;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(g, m, &err)) << err;
  return m;
}

/** Every junction moved by up to `amount` in x and in y, at random (uniform, the seed's). */
void MoveJunctionsAtRandom(Mesh& m, double amount, std::uint64_t seed)
{
  std::mt19937_64 random64(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& j : m.junctions)
  {
    j.pos.x += amount * u(random64);
    j.pos.y += amount * u(random64);
  }
}

/** The iterative back-end's blocks of this many unknowns while it lives (then the default). */
struct IterativeBlocks
{
  explicit IterativeBlocks(int unknowns) { SetIterativeBlockUnknowns(unknowns); }
  ~IterativeBlocks() { SetIterativeBlockUnknowns(IterativeBlockUnknowns); }
  IterativeBlocks(const IterativeBlocks&) = delete;
  IterativeBlocks& operator=(const IterativeBlocks&) = delete;
};

/** ... and their overlap. */
struct IterativeRings
{
  explicit IterativeRings(int rings) { SetIterativeOverlap(rings); }
  ~IterativeRings() { SetIterativeOverlap(IterativeOverlap); }
  IterativeRings(const IterativeRings&) = delete;
  IterativeRings& operator=(const IterativeRings&) = delete;
};

/** A relaxed Lloyd-smoothed network (T1 on), then its targets changed by `change` (0: none). */
Mesh WarmFrame(Boundary b, long long cells, std::uint64_t seed, double change, std::uint64_t changeSeed)
{
  Mesh m = Voronoi(b, cells, seed, 3);
  EXPECT_TRUE(RelaxNewton(m, foamtest::Newton(200, 0.05)).converged);
  if (change > 0.0)
  {
    ApplyPolydispersity(m, change, changeSeed);
  }
  return m;
}

/** A network with curved films, and pressures that match neither them nor each other. */
Mesh Curved(Boundary b, std::uint64_t seed)
{
  Mesh m = Voronoi(b, 40, seed);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& t : m.bulges)
  {
    t = 0.4 * u(random);
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      m.cells[f].pressure += 20.0 * Gamma * u(random);
    }
  }
  for (auto& j : m.junctions)
  {
    j.pos.x += 0.02 * u(random);
    j.pos.y += 0.02 * u(random);
  }
  return m;
}

/** The unknown i of the primal part (junction x, y, then bulges), by reference. */
double& Primal(Mesh& m, int i)
{
  const int nv = 2 * m.NumberOfJunctions();
  if (i < nv)
  {
    return (i & 1) ? m.junctions[i / 2].pos.y : m.junctions[i / 2].pos.x;
  }
  return m.bulges[i - nv];
}

/** Tolerances near rounding (relative areas of 1e-12 on coordinates of order 10). */
NewtonOptions Tight(NewtonMethod method, int iterations = 100)
{
  NewtonOptions o = foamtest::Newton(iterations, 0.0, method);
  o.areaTolerance = 1e-12;
  o.angleTolerance = 1e-10;
  return o;
}

/** Energy, pressures (periodic: up to the mean), junctions (up to a rigid motion). */
void ExpectSameEquilibrium(const Mesh& a, const Mesh& b)
{
  const SolveOptions o;
  EXPECT_NEAR(Measure(a, o).energy / Measure(b, o).energy, 1.0, 1e-10);
  double meanA = 0.0, meanB = 0.0;
  if (a.IsPeriodic())
  {
    for (Index f = 0; f < a.NumberOfFaces(); ++f)
    {
      meanA += a.cells[f].pressure / a.NumberOfFaces();
      meanB += b.cells[f].pressure / b.NumberOfFaces();
    }
  }
  double worst = 0.0;
  for (Index f = 0; f < a.NumberOfFaces(); ++f)
  {
    worst = std::max(worst, std::abs((a.cells[f].pressure - meanA) - (b.cells[f].pressure - meanB)) / Gamma);
  }
  EXPECT_LT(worst, 1e-8) << "pressures differ by " << worst << " gamma";
  EXPECT_LT(JunctionDistanceModuloRigidMotion(a, b), 1e-8);
}
} // namespace

TEST(SaddlePoint, LagrangianPiecesMatchDifferences)
{
  // The gradient of L / gamma, its Hessian (the primal block of K) and the area rows B, each
  // against central differences of the piece below it, on curved networks whose pressures match
  // nothing (the film Hessian's pressure terms are then all at work).
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = Curved(b, 3);
    Eigen::VectorXd g, c;
    Eigen::SparseMatrix<double> K;
    double L = 0.0;
    SaddlePointPieces(m, Gamma, g, K, c, L);
    const Eigen::MatrixXd Kd = Eigen::MatrixXd(K).selfadjointView<Eigen::Lower>();
    const int ny = static_cast<int>(g.size());
    const int nc = static_cast<int>(c.size());
    ASSERT_EQ(Kd.rows(), ny + nc);
    EXPECT_EQ(nc, m.IsPeriodic() ? m.NumberOfCells() - 1 : m.NumberOfCells()); // torus: one gauge
    double gradError = 0.0, gradScale = 0.0, hessError = 0.0, hessScale = 0.0, bError = 0.0,
           bScale = 0.0;
    for (int i = 0; i < ny; ++i)
    {
      const double h = 1e-6;
      Mesh p = m, q = m;
      Primal(p, i) += h;
      Primal(q, i) -= h;
      Eigen::VectorXd gp, gq, cp, cq;
      Eigen::SparseMatrix<double> Kp;
      double Lp = 0.0, Lq = 0.0;
      SaddlePointPieces(p, Gamma, gp, Kp, cp, Lp);
      SaddlePointPieces(q, Gamma, gq, Kp, cq, Lq);
      gradError = std::max(gradError, std::abs((Lp - Lq) / (2 * h) - g[i]));
      gradScale = std::max(gradScale, std::abs(g[i]));
      for (int j = 0; j < ny; ++j)
      {
        hessError = std::max(hessError, std::abs((gp[j] - gq[j]) / (2 * h) - Kd(j, i)));
        hessScale = std::max(hessScale, std::abs(Kd(j, i)));
      }
      for (int k = 0; k < nc; ++k)
      {
        bError = std::max(bError, std::abs((cp[k] - cq[k]) / (2 * h) - Kd(ny + k, i)));
        bScale = std::max(bScale, std::abs(Kd(ny + k, i)));
      }
    }
    // Differences of L lose about |L| 1e-16 / h to rounding; of g and c far less.
    EXPECT_LT(gradError, 1e-9 * std::abs(L) / 1e-6 + 1e-8 * gradScale) << "gradient";
    EXPECT_LT(hessError, 1e-7 * hessScale) << "Hessian";
    EXPECT_LT(bError, 1e-7 * bScale) << "area rows";
    EXPECT_GT(hessScale, 0.0);
  }
}

TEST(SaddlePoint, StationaryExactlyAtTheEquilibrium)
{
  // Stationarity of the Lagrangian is Laplace-Young and 120 degrees: at an equilibrium reached by
  // the residual rows (Levenberg-Marquardt) its gradient and constraints vanish; away from it not.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = Voronoi(b, 150, 4, 5, 0.1);
    ASSERT_TRUE(RelaxNewton(m, Tight(NewtonMethod::LevenbergMarquardt)).converged);
    Eigen::VectorXd g, c;
    Eigen::SparseMatrix<double> K;
    double L = 0.0;
    SaddlePointPieces(m, Gamma, g, K, c, L);
    EXPECT_LT(g.lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LT(c.lpNorm<Eigen::Infinity>(), 1e-12);
    m.junctions[7].pos.x += 1e-3;
    SaddlePointPieces(m, Gamma, g, K, c, L);
    EXPECT_GT(g.lpNorm<Eigen::Infinity>(), 1e-4);
  }
}

/** The reference cases (FOAM-PHYSICS.md) from perturbed starts and random networks near
 *  equilibrium, to be relaxed without T1 flips (the same topology). */
std::vector<std::pair<std::string, Mesh>> ReferenceCases()
{
  std::vector<std::pair<std::string, Mesh>> cases;
  std::string err;
  Mesh m;
  EXPECT_TRUE(MakeDoubleBubble(1.0, 1.0, Gamma, m, &err)) << err;
  m.junctions[1].pos.y += 0.03;
  cases.emplace_back("symmetric double bubble", m);
  EXPECT_TRUE(MakeDoubleBubble(2.5, 1.0, Gamma, m, &err)) << err;
  m.junctions[0].pos.x -= 0.02;
  cases.emplace_back("unequal double bubble", m);
  EXPECT_TRUE(MakeTripleBubble(1.0, Gamma, m, &err)) << err;
  m.junctions[0].pos.x += 0.02;
  cases.emplace_back("triple bubble", m);
  EXPECT_TRUE(MakeFlower(5, 1.0, m, &err)) << err;
  cases.emplace_back("flower (straight start)", m);
  EXPECT_TRUE(MakePeriodicHoneycomb(4, 4, m, &err)) << err;
  ApplyPolydispersity(m, 0.05, 3);
  cases.emplace_back("perturbed periodic honeycomb", m);
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    // A relaxed random foam (T1 flips on the way) with its targets spread by 2%: an equilibrium
    // in its topology exists (a raw start without flips has none: films collapse). Without
    // two-sided cells: a lens on a film can slide along it (a neutral mode: equilibria that
    // differ in the lens's place only).
    Mesh r;
    for (std::uint64_t seed = 9;; ++seed)
    {
      r = Voronoi(b, 300, seed, 3);
      EXPECT_TRUE(RelaxNewton(r, foamtest::Newton(200, 0.05)).converged);
      bool lens = false;
      for (Index f = 0; f < r.NumberOfFaces(); ++f)
      {
        lens = lens || (!r.IsGhost(f) && r.Sides(f) == 2);
      }
      if (!lens || seed > 30)
      {
        break;
      }
    }
    ApplyPolydispersity(r, 0.02, 17);
    cases.emplace_back(std::string("random ") + BoundaryName(b), r);
  }
  return cases;
}

TEST(LinearSolver, AutoPivotsWhereEigenAloneIsInaccurate)
{
  // [[e, 1], [1, e]]: both diagonal entries tiny, so Eigen's LDL^T (no pivoting, any order)
  // takes e as its first pivot and loses the solution; its count of negative pivots is still
  // right (eigenvalues e - 1 and e + 1). Auto checks each solve's backward error and makes the
  // factorization again with pivoting (MUMPS).
  if (!LinearBackendAvailable(LinearBackend::Mumps))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  const double e = 1e-20;
  SymmetricMatrix a(2, 2);
  std::vector<Eigen::Triplet<double>> t = { { 0, 0, e }, { 1, 0, 1.0 }, { 1, 1, e } };
  a.setFromTriplets(t.begin(), t.end());
  const Eigen::Vector2d b(1.0, 1.0);
  const Eigen::Matrix2d dense = Eigen::MatrixXd(a).selfadjointView<Eigen::Lower>();
  auto error = [&](LinearBackend backend) {
    std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, backend);
    s->SetSaddlePointBlocks(1);
    EXPECT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
    EXPECT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
    EXPECT_EQ(s->NegativeEigenvalues(), 1) << s->Name();
    Eigen::VectorXd x = b;
    EXPECT_TRUE(s->Solve(x)) << s->Message();
    return (dense * x - b).norm();
  };
  EXPECT_GT(error(LinearBackend::Eigen), 0.1); // the case is one where pivoting matters
  EXPECT_LT(error(LinearBackend::Auto), 1e-12);
}

TEST(SaddlePoint, SameEquilibriumAsLevenbergMarquardt)
{
  // The reference cases: energy to 1e-10, pressures to 1e-8 gamma, junctions to 1e-8 (up to a
  // rigid motion and, periodic, the pressure gauge).
  const std::vector<std::pair<std::string, Mesh>> cases = ReferenceCases();
  for (const auto& [name, start] : cases)
  {
    SCOPED_TRACE(name);
    Mesh a = start, b = start;
    const EquilibriumReport ra = RelaxNewton(a, Tight(NewtonMethod::SaddlePoint));
    const EquilibriumReport rb = RelaxNewton(b, Tight(NewtonMethod::LevenbergMarquardt));
    ASSERT_TRUE(ra.converged) << ra.ToString();
    ASSERT_TRUE(rb.converged) << rb.ToString();
    EXPECT_FALSE(ra.fallback);
    ExpectSameEquilibrium(a, b);
    std::cout << name << ": saddle point " << ra.sweeps << " iterations (" << ra.factorizations
              << " factorizations), Levenberg-Marquardt " << rb.sweeps << " ("
              << rb.factorizations << ")\n";
  }
}

namespace
{
/** A back-end against the default one (our sequential MUMPS): the reference cases to 1e-10 in
 *  energy, 1e-8 gamma in pressures, 1e-8 in junctions; a raw random network with T1 flips, free
 *  and periodic, to the same energy; and the 12-flower's saddle (Levenberg-Marquardt's
 *  equilibrium, perturbed by 1e-3) left downhill, its negative curvature seen by the back-end's
 *  inertia. */
/** The reference cases, random networks (raw starts with their T1 flips, or, with `warm`, warm
 *  frames: a path that differs in rounding may flip other films on a raw start) and the
 *  perturbed 12-sided flower: the back-end reaches the default one's equilibria. */
void ExpectSameEquilibria(LinearBackend backend, bool warm = false)
{
  for (const auto& [name, start] : ReferenceCases())
  {
    SCOPED_TRACE(name);
    Mesh a = start, b = start;
    NewtonOptions o = Tight(NewtonMethod::SaddlePoint);
    const EquilibriumReport ra = RelaxNewton(a, o);
    o.linearSolver = backend;
    const EquilibriumReport rb = RelaxNewton(b, o);
    ASSERT_TRUE(ra.converged) << ra.ToString();
    ASSERT_TRUE(rb.converged) << rb.ToString();
    EXPECT_FALSE(rb.fallback);
    ExpectSameEquilibrium(a, b);
  }
  // Relaxes a with the default back-end and b with this one (T1 on).
  auto relaxBoth = [&](Mesh& a, Mesh& b) {
    NewtonOptions o = foamtest::Newton(300, 0.05);
    o.fallback = false;
    const EquilibriumReport ra = RelaxNewton(a, o);
    o.linearSolver = backend;
    const EquilibriumReport rb = RelaxNewton(b, o);
    EXPECT_TRUE(ra.converged) << ra.ToString();
    EXPECT_TRUE(rb.converged) << rb.ToString();
    return std::make_pair(ra, rb);
  };
  for (Boundary boundary : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(boundary));
    for (double change : warm ? std::vector<double>{ 0.01, 0.05 } : std::vector<double>{})
    {
      SCOPED_TRACE(change);
      // (0.05: seeds whose films flip after the first convergence.)
      Mesh a = WarmFrame(boundary, 600, 3, change, boundary == Boundary::Free ? 1 : 3), b = a;
      const auto [ra, rb] = relaxBoth(a, b);
      ASSERT_TRUE(ra.converged && rb.converged);
      EXPECT_EQ(ra.t1Flips, rb.t1Flips);
      EXPECT_TRUE(change < 0.05 || rb.t1Flips > 0) << rb.ToString();
      ExpectSameEquilibrium(a, b);
    }
    if (warm)
    {
      continue;
    }
    Mesh a = Voronoi(boundary, 150, 4), b = a;
    const auto [ra, rb] = relaxBoth(a, b);
    ASSERT_TRUE(ra.converged && rb.converged);
    EXPECT_GT(rb.t1Flips, 0);
    EXPECT_NEAR(ra.energy / rb.energy, 1.0, 1e-10) << ra.t1Flips << " against " << rb.t1Flips << " flips";
  }
  std::string err;
  Mesh twelve;
  ASSERT_TRUE(MakeFlower(12, 1.0, twelve, &err)) << err;
  const EquilibriumReport saddle = RelaxNewton(twelve, Tight(NewtonMethod::LevenbergMarquardt));
  ASSERT_TRUE(saddle.converged) << saddle.ToString();
  MoveJunctionsAtRandom(twelve, 1e-3, 5);
  NewtonOptions o = foamtest::Newton(300, 0.05);
  o.fallback = false;
  o.linearSolver = backend;
  const EquilibriumReport r = RelaxNewton(twelve, o);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_LT(r.energy, saddle.energy * (1.0 - 1e-6));
  EXPECT_TRUE(InertiaOf(twelve, Gamma).Stable());
}
} // namespace

TEST(SaddlePoint, PetscBackEndReachesTheSameEquilibria)
{
  // Issue 15: the saddle point through PETSc (its Cholesky with MUMPS, the inertia from it).
  if (!LinearBackendAvailable(LinearBackend::Petsc))
  {
    GTEST_SKIP() << "built without PETSc";
  }
  ExpectSameEquilibria(LinearBackend::Petsc);
}

TEST(SaddlePoint, IterativeBackEndReachesTheSameEquilibria)
{
  // Issue 15: GMRES with additive Schwarz, which cannot tell the inertia: its steps are taken
  // where they curve upwards. Blocks of 300 unknowns, so that these networks have several. On
  // warm frames (with flips, too): raw starts flip other films with these blocks than with the
  // direct solves, and so end at other local minima (the periodic 150-cell start: 7 against 10
  // flips, energy 2e-3 apart).
  if (!LinearBackendAvailable(LinearBackend::Iterative))
  {
    GTEST_SKIP() << "built without PETSc";
  }
  const IterativeBlocks blocks(300);
  ExpectSameEquilibria(LinearBackend::Iterative, true);
}

TEST(SaddlePoint, MixedPrecisionBackEndReachesTheSameEquilibria)
{
  // mumps-mixed: a single-precision factor (its inertia from the floored diagonal), solves
  // refined in double.
  if (!LinearBackendAvailable(LinearBackend::MumpsMixed))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  ExpectSameEquilibria(LinearBackend::MumpsMixed);
}

TEST(SaddlePoint, StiffStepsChangeThePressuresByTheGradientAlone)
{
  // With H shifted by delta D, a step still restores the areas (B dy = -c), and the part of the
  // multipliers' change that does so grows like delta |c|: kept, it makes the pressures explode
  // in stiff steps. Above the split's shift the change comes from the gradient alone, which
  // tends to the D-weighted least-squares change whatever delta is: the same for shifts of 1e3,
  // 1e5 and 1e7 (with the whole KKT solution it grows a hundredfold from one to the next), and
  // on the scale of the pressures' own spread.
  for (Boundary b : { Boundary::Periodic, Boundary::Free })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 200, 3, 0.0, 0);
    double low = 1e300, high = -1e300;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      low = std::min(low, m.cells[f].pressure);
      high = std::max(high, m.cells[f].pressure);
    }
    // Area errors of 20%, and films and junctions off their equilibrium (a gradient too).
    ApplyPolydispersity(m, 0.2, 7);
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double size = std::sqrt(CellArea(m, 0));
    for (auto& j : m.junctions)
    {
      j.pos.x += 0.01 * size * u(random);
      j.pos.y += 0.01 * size * u(random);
    }
    for (double& t : m.bulges)
    {
      t += 0.02 * u(random);
    }
    std::vector<double> norms;
    for (double delta : { 1e3, 1e5, 1e7 })
    {
      std::vector<double> change;
      ASSERT_TRUE(SaddlePointStepPressures(m, Gamma, delta, change));
      double squares = 0.0, largest = 0.0;
      for (double x : change)
      {
        squares += x * x;
        largest = std::max(largest, std::abs(x));
      }
      norms.push_back(std::sqrt(squares));
      std::cout << BoundaryName(b) << " shift " << delta << ": pressure change " << norms.back()
                << " (largest " << largest << ", spread " << high - low << ")\n";
      EXPECT_LT(largest, 10.0 * (high - low));
    }
    EXPECT_NEAR(norms[1] / norms[0], 1.0, 0.05);
    EXPECT_NEAR(norms[2] / norms[1], 1.0, 0.01);
  }
}

TEST(SaddlePoint, InertiaTellsAStableFoamFromASaddle)
{
  // Stable: equilibria of the honeycomb, the 6-flower, a relaxed random foam. A known saddle: the
  // 12-flower (a 12-sided cell in a ring of twelve 4-sided cells), whose equilibrium the residual
  // rows reach but which nine motions at fixed areas take downhill; from it, perturbed, the saddle
  // point's steps go downhill to a lower energy and a stable state.
  std::string err;
  Mesh honeycomb;
  ASSERT_TRUE(MakePeriodicHoneycomb(4, 4, honeycomb, &err)) << err;
  EXPECT_TRUE(InertiaOf(honeycomb, Gamma).Stable());
  Mesh six;
  ASSERT_TRUE(MakeFlower(6, 1.0, six, &err)) << err;
  ASSERT_TRUE(RelaxNewton(six, Tight(NewtonMethod::LevenbergMarquardt)).converged);
  EXPECT_TRUE(InertiaOf(six, Gamma).Stable());
  Mesh random = Voronoi(Boundary::Free, 200, 6);
  ASSERT_TRUE(RelaxNewton(random, foamtest::Newton(200, 0.05)).converged);
  // A free cluster's rotation is a zero mode only at the exact equilibrium: at the default
  // tolerances (area errors of 4e-10 here) its curvature can be a little below the smallest
  // shift, and one more iteration to tight tolerances (the same equilibrium, energy to 1e-12)
  // makes it the rotation it is.
  NewtonOptions tight = Tight(NewtonMethod::SaddlePoint);
  tight.t1.distance = 0.05;
  ASSERT_TRUE(RelaxNewton(random, tight).converged);
  EXPECT_TRUE(InertiaOf(random, Gamma).Stable());

  Mesh twelve;
  ASSERT_TRUE(MakeFlower(12, 1.0, twelve, &err)) << err;
  const EquilibriumReport saddle = RelaxNewton(twelve, Tight(NewtonMethod::LevenbergMarquardt));
  ASSERT_TRUE(saddle.converged) << saddle.ToString();
  const SaddlePointInertia inertia = InertiaOf(twelve, Gamma);
  EXPECT_FALSE(inertia.Stable());
  EXPECT_GT(inertia.negative, inertia.constraints);
  std::cout << "12-flower: " << inertia.negative - inertia.constraints
            << " directions downhill at fixed areas\n";
  Mesh escaped = twelve;
  MoveJunctionsAtRandom(escaped, 1e-3, 5);
  NewtonOptions o = foamtest::Newton(300, 0.05); // downhill, films may have to flip
  o.fallback = false;                             // the saddle point itself must leave the saddle
  const EquilibriumReport r = RelaxNewton(escaped, o);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_LT(r.energy, saddle.energy * (1.0 - 1e-6));
  EXPECT_TRUE(InertiaOf(escaped, Gamma).Stable());
  EXPECT_TRUE(Validate(escaped).Ok()) << Problems(Validate(escaped));
}

TEST(SaddlePoint, BatchFlipsNeverFlipBack)
{
  // Raw Poisson-Voronoi starts with T1: converged, no film flipped twice, and fewer flips than the
  // earlier each-iteration rule (which also flips films the relaxation lengthens again).
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh start = Voronoi(b, 500, 1);
    Mesh batch = start, each = start;
    NewtonOptions o = foamtest::Newton(200, 0.05);
    o.fallback = false;
    const EquilibriumReport rb = RelaxNewton(batch, o);
    const EquilibriumReport re =
      RelaxNewton(each, foamtest::Newton(200, 0.05, NewtonMethod::LevenbergMarquardt));
    ASSERT_TRUE(rb.converged) << rb.ToString();
    ASSERT_TRUE(re.converged) << re.ToString();
    EXPECT_TRUE(Validate(batch).Ok()) << Problems(Validate(batch));
    EXPECT_EQ(rb.t1FlipBacks, 0) << rb.ToString();
    EXPECT_GT(rb.t1Flips, 0);
    EXPECT_LT(rb.t1Flips, re.t1Flips);
    std::cout << BoundaryName(b) << ": batch " << rb.t1Flips << " flips in " << rb.t1Batches
              << " batches, " << rb.sweeps << " iterations; each iteration " << re.t1Flips
              << " flips, " << re.sweeps << " iterations\n";
  }
}

TEST(SaddlePoint, WarmFramesConvergeQuadratically)
{
  // A relaxed foam with its targets changed by 1% (a coarsening step's change): Newton's
  // quadratic convergence, a handful of iterations, no fallback.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 400, 2, 0.01, 8);
    const EquilibriumReport r = RelaxNewton(m, foamtest::Newton(50, 0.05));
    ASSERT_TRUE(r.converged) << r.ToString();
    EXPECT_FALSE(r.fallback);
    EXPECT_LE(r.sweeps, 8) << r.ToString();
  }
}

namespace
{
/** Every back-end built in (those that are not are named on the output). */
std::vector<LinearBackend> BuiltInBackends()
{
  std::vector<LinearBackend> built;
  for (LinearBackend backend : { LinearBackend::Auto, LinearBackend::Mumps, LinearBackend::Cholmod,
         LinearBackend::Eigen, LinearBackend::Petsc, LinearBackend::MumpsMixed })
  {
    if (LinearBackendAvailable(backend))
    {
      built.push_back(backend);
    }
    else
    {
      std::cout << LinearBackendName(backend) << " is not built in\n";
    }
  }
  return built;
}
} // namespace

TEST(LinearSolver, BackEndsSolveAndCountTheInertia)
{
  // A small symmetric saddle-point matrix (two positive, one negative eigenvalue) and a positive
  // definite one, through every back-end built in: the same solutions, the right inertia.
  SymmetricMatrix kkt(3, 3), spd(3, 3);
  std::vector<Eigen::Triplet<double>> t = { { 0, 0, 2.0 }, { 1, 1, 1.0 }, { 2, 0, 1.0 },
    { 2, 1, 1.0 }, { 2, 2, -1e-14 } };
  kkt.setFromTriplets(t.begin(), t.end());
  t = { { 0, 0, 4.0 }, { 1, 0, 1.0 }, { 1, 1, 3.0 }, { 2, 1, 1.0 }, { 2, 2, 2.0 } };
  spd.setFromTriplets(t.begin(), t.end());
  const Eigen::Vector3d b(1.0, 2.0, 3.0);
  for (LinearBackend backend : BuiltInBackends())
  {
    SCOPED_TRACE(LinearBackendName(backend));
    for (MatrixKind kind : { MatrixKind::Indefinite, MatrixKind::PositiveDefinite })
    {
      const SymmetricMatrix& a = kind == MatrixKind::Indefinite ? kkt : spd;
      std::unique_ptr<LinearSolver> s = MakeLinearSolver(kind, backend);
      ASSERT_TRUE(s) << "no solver";
      ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
      EXPECT_GT(s->PredictedBytes(), 0.0);
      ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
      if (kind == MatrixKind::Indefinite)
      {
        EXPECT_EQ(s->NegativeEigenvalues(), 1) << s->Name();
      }
      Eigen::VectorXd x = b;
      ASSERT_TRUE(s->Solve(x));
      const Eigen::Matrix3d dense = Eigen::MatrixXd(a).selfadjointView<Eigen::Lower>();
      // mumps-mixed refines to a normwise backward error of 1e-12 (|A| |x| + |b| is about 10
      // here), the others solve in double.
      EXPECT_LT((dense * x - b).norm(), backend == LinearBackend::MumpsMixed ? 1e-11 : 1e-12)
        << s->Name();
      // A limit below the factor: refused before anything is factorized.
      std::unique_ptr<LinearSolver> small = MakeLinearSolver(kind, backend);
      EXPECT_EQ(small->Analyse(a, 1.0), LinearStatus::TooLarge);
    }
    // A positive definite solver given an indefinite matrix says so.
    std::unique_ptr<LinearSolver> pd = MakeLinearSolver(MatrixKind::PositiveDefinite, backend);
    ASSERT_EQ(pd->Analyse(kkt, 0.0), LinearStatus::Ok);
    EXPECT_NE(pd->Factorize(kkt), LinearStatus::Ok);
  }
}

namespace
{
/** A saddle-point matrix of a side x side grid: [L + I, C'; C, 0], L the grid's Laplacian
 *  (scaled by `scale`), C summing each run of four consecutive unknowns (side^2 / 4 constraints).
 *  Its inertia: side^2 positive eigenvalues, side^2 / 4 negative ones; also with -shift on the
 *  constraints' diagonal (as a shifted Newton system has it). */
SymmetricMatrix GridSaddlePoint(int side, double scale, double shift = 0.0)
{
  const int n = side * side, m = n / 4;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < side; ++i)
  {
    for (int j = 0; j < side; ++j)
    {
      const int k = i * side + j;
      t.emplace_back(k, k, 1.0 + 4.0 * scale);
      if (j + 1 < side)
      {
        t.emplace_back(k + 1, k, -scale);
      }
      if (i + 1 < side)
      {
        t.emplace_back(k + side, k, -scale);
      }
    }
  }
  for (int r = 0; r < m; ++r)
  {
    for (int q = 0; q < 4; ++q)
    {
      t.emplace_back(n + r, 4 * r + q, 1.0);
    }
    if (shift != 0.0)
    {
      t.emplace_back(n + r, n + r, -shift);
    }
  }
  SymmetricMatrix a(n + m, n + m);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

/** A right-hand side with no symmetry of the grid's: b_i = sin(0.37 i + phase) + 0.5. */
Eigen::VectorXd WaveRightHandSide(Eigen::Index n, double phase = 0.0)
{
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    b[i] = std::sin(0.37 * static_cast<double>(i) + phase) + 0.5;
  }
  return b;
}

/** Solves a x = b with the solver's factorization (of a): the residual's largest entry over
 *  1 + |x|_inf, or -1 (with a failure) if the solve failed. */
double SolveResidual(LinearSolver& s, const SymmetricMatrix& a, const Eigen::VectorXd& b)
{
  Eigen::VectorXd x = b;
  if (!s.Solve(x))
  {
    ADD_FAILURE() << s.Message();
    return -1.0;
  }
  const Eigen::VectorXd r = b - a.selfadjointView<Eigen::Lower>() * x;
  return r.lpNorm<Eigen::Infinity>() / (1.0 + x.lpNorm<Eigen::Infinity>());
}
} // namespace

TEST(LinearSolver, EveryBackEndAnswersItsPredictionsBeforeAnAnalysis)
{
  // A solve that converged at its start never analyses a matrix, and the trace still asks the
  // solver for its predicted factor (auto crashed there, on a null back-end): nothing predicted.
  for (LinearBackend backend : BuiltInBackends())
  {
    SCOPED_TRACE(LinearBackendName(backend));
    for (MatrixKind kind : { MatrixKind::Indefinite, MatrixKind::PositiveDefinite })
    {
      std::unique_ptr<LinearSolver> s = MakeLinearSolver(kind, backend);
      if (!s)
      {
        continue; // e.g. MUMPS in single precision for positive definite matrices
      }
      EXPECT_EQ(s->PredictedBytes(), 0.0) << s->Name();
      const double flops = s->PredictedFlops();
      EXPECT_TRUE(flops == 0.0 || flops == -1.0) << s->Name() << ": " << flops; // -1: not known
    }
  }
}

TEST(LinearSolver, MumpsKeepsItsWorkspaceAcrossFactorizationsAndPatterns)
{
  // MUMPS works in a workspace of ours (WK_USER), kept from one factorization to the next and
  // grown when an analysis asks for more: the same solver factorizes a small system, the same
  // pattern with other values, a system needing far more workspace, and the small one again,
  // each solved to the round-off with the right inertia (its single-column products by
  // dgemv and dtrsv).
  if (!LinearBackendAvailable(LinearBackend::Mumps))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Mumps);
  ASSERT_TRUE(s);
  double smallBytes = 0.0;
  for (const auto& [side, scale] : std::vector<std::pair<int, double>>{
         { 20, 1.0 }, { 20, 3.0 }, { 160, 1.0 }, { 160, 0.5 }, { 20, 2.0 } })
  {
    SCOPED_TRACE(
      std::to_string(side) + " x " + std::to_string(side) + ", scale " + std::to_string(scale));
    const SymmetricMatrix a = GridSaddlePoint(side, scale);
    ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
    if (side == 20)
    {
      smallBytes = s->PredictedBytes();
    }
    else
    {
      EXPECT_GT(s->PredictedBytes(), 10.0 * smallBytes) << "the large system is not larger";
    }
    ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
    EXPECT_EQ(s->NegativeEigenvalues(), side * side / 4);
    // The solves' single-column products go through our dgemv / dtrsv routing
    // (FoamMumpsBlas.cxx): the round-off check below is also that routing's.
    const long long routed = MumpsSingleColumnBlasCalls();
    for (int rhs = 0; rhs < 2; ++rhs)
    {
      const double residual = SolveResidual(*s, a, WaveRightHandSide(a.cols(), rhs));
      EXPECT_GE(residual, 0.0);
      EXPECT_LT(residual, 1e-11);
    }
    EXPECT_GT(MumpsSingleColumnBlasCalls(), routed) << "MUMPS's solves did not reach the routing";
  }
}

TEST(LinearSolver, ReleaseFreesTheFactorizationAndAnAnalysisFollows)
{
  // Release (before the analysis of a new pattern) frees the factorization and the analysis;
  // the same solver then analyses (keeping its ordering where asked) and factorizes again,
  // solving to the round-off with the right inertia.
  for (LinearBackend backend : BuiltInBackends())
  {
    SCOPED_TRACE(LinearBackendName(backend));
    std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, backend);
    ASSERT_TRUE(s);
    for (int round = 0; round < 3; ++round)
    {
      SCOPED_TRACE("round " + std::to_string(round));
      const SymmetricMatrix a = GridSaddlePoint(40, 1.0 + round, 1e-3); // (Eigen: no zero pivot)
      ASSERT_EQ(s->Analyse(a, 0.0, round > 0), LinearStatus::Ok) << s->Message();
      ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
      EXPECT_EQ(s->NegativeEigenvalues(), 40 * 40 / 4);
      const double residual = SolveResidual(*s, a, WaveRightHandSide(a.cols(), round));
      EXPECT_GE(residual, 0.0);
      EXPECT_LT(residual, 1e-10);
      s->Release();
      if (backend == LinearBackend::Mumps || backend == LinearBackend::Petsc)
      {
        // Nothing of the analysis is left.
        EXPECT_EQ(s->PredictedBytes(), 0.0);
        EXPECT_EQ(s->Factorize(a), LinearStatus::Failed);
      }
    }
  }
}

TEST(LinearSolver, IterativeSolvesToTheToleranceItIsGivenWithoutTheInertia)
{
  // Issue 15: LinearBackend::Iterative (GMRES, additive Schwarz over blocks of the unknowns):
  // several blocks, solves to the relative residual asked for (a tight one takes more Krylov
  // iterations than a loose one), and no inertia; a direct back-end is not iterative.
  if (!LinearBackendAvailable(LinearBackend::Iterative))
  {
    GTEST_SKIP() << "PETSc is not built in";
  }
  const IterativeBlocks blocks(1000);
  const IterativeRings overlap(0); // (with the default overlap, 1e-3 takes one iteration)
  const int side = 60;
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Iterative);
  ASSERT_TRUE(s);
  s->SetSaddlePointBlocks(side * side);
  ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
  ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
  EXPECT_TRUE(s->Iterative());
  EXPECT_EQ(s->NegativeEigenvalues(), -1);
  EXPECT_NE(s->Name().find("(5 blocks)"), std::string::npos) << s->Name(); // 4,500 unknowns
  const Eigen::VectorXd b = WaveRightHandSide(a.cols());
  long long before = s->KrylovIterations();
  std::vector<long long> iterations;
  for (double tolerance : { 1e-3, 1e-10 })
  {
    SCOPED_TRACE(tolerance);
    s->SetSolveTolerance(tolerance);
    Eigen::VectorXd x = b;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    const double relative = (b - a.selfadjointView<Eigen::Lower>() * x).norm() / b.norm();
    EXPECT_LE(relative, tolerance);
    iterations.push_back(s->KrylovIterations() - before);
    before = s->KrylovIterations();
    EXPECT_GT(iterations.back(), 1);
  }
  EXPECT_LT(iterations[0], iterations[1]);
  std::unique_ptr<LinearSolver> direct = MakeLinearSolver(MatrixKind::Indefinite);
  ASSERT_TRUE(direct);
  EXPECT_FALSE(direct->Iterative());
  EXPECT_EQ(direct->KrylovIterations(), 0);
}

TEST(LinearSolver, IterativeBlocksStayLocalWhateverTheNumbering)
{
  // The blocks are runs of consecutive unknowns where the numbering is local (the generator's);
  // numbered at random, they follow a breadth-first order instead: a grid saddle point with its
  // primal unknowns shuffled solves in less than three times the Krylov iterations of grid
  // order.
  if (!LinearBackendAvailable(LinearBackend::Iterative))
  {
    GTEST_SKIP() << "PETSc is not built in";
  }
  const IterativeBlocks blocks(1000);
  const IterativeRings overlap(0); // (wide overlaps would hide scattered blocks)
  const int side = 60, primal = side * side;
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  std::vector<int> shuffled(a.cols());
  for (int i = 0; i < static_cast<int>(a.cols()); ++i)
  {
    shuffled[i] = i;
  }
  std::mt19937 random(7);
  std::shuffle(shuffled.begin(), shuffled.begin() + primal, random);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic> p(
    Eigen::Map<Eigen::VectorXi>(shuffled.data(), a.cols()));
  SymmetricMatrix full = a.selfadjointView<Eigen::Lower>();
  full = full.twistedBy(p);
  const SymmetricMatrix b = full.triangularView<Eigen::Lower>();
  std::vector<long long> iterations;
  for (const SymmetricMatrix* m : { &a, &b })
  {
    std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Iterative);
    ASSERT_TRUE(s);
    s->SetSaddlePointBlocks(primal);
    ASSERT_EQ(s->Analyse(*m, 0.0), LinearStatus::Ok) << s->Message();
    ASSERT_EQ(s->Factorize(*m), LinearStatus::Ok) << s->Message();
    s->SetSolveTolerance(1e-8);
    const Eigen::VectorXd rhs = WaveRightHandSide(m->cols());
    Eigen::VectorXd x = rhs;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    EXPECT_LE((rhs - m->selfadjointView<Eigen::Lower>() * x).norm(), 1e-8 * rhs.norm());
    iterations.push_back(s->KrylovIterations());
  }
  // Measured: 9 in grid order (strips of rows), 22 shuffled (diagonal bands), 59 shuffled with
  // blocks of consecutive unknowns.
  EXPECT_LT(iterations[1], 3 * iterations[0]) << iterations[0] << " in grid order";
}

TEST(LinearSolver, IterativeBlocksOverlapByTheRingsTheyAreGiven)
{
  // Each additive-Schwarz block takes SetIterativeOverlap's rings of the matrix's graph beyond
  // itself: with them a grid saddle point solves in less than half the Krylov iterations of
  // blocks without overlap. (Until a later session PETSc was given the blocks as overlapping
  // ones, and kept them as they were: the same iterations with any overlap.)
  if (!LinearBackendAvailable(LinearBackend::Iterative))
  {
    GTEST_SKIP() << "PETSc is not built in";
  }
  const IterativeBlocks blocks(1000);
  const int side = 60;
  const SymmetricMatrix a = GridSaddlePoint(side, 100.0, 1e-10);
  const Eigen::VectorXd rhs = WaveRightHandSide(a.cols());
  std::vector<long long> iterations;
  for (int rings : { 0, IterativeOverlap })
  {
    const IterativeRings overlap(rings);
    std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Iterative);
    ASSERT_TRUE(s);
    s->SetSaddlePointBlocks(side * side);
    ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
    ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
    s->SetSolveTolerance(1e-8);
    Eigen::VectorXd x = rhs;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    EXPECT_LE((rhs - a.selfadjointView<Eigen::Lower>() * x).norm(), 1e-8 * rhs.norm());
    iterations.push_back(s->KrylovIterations());
  }
  // Measured: 14 without overlap, 3 with it.
  EXPECT_LT(2 * iterations[1], iterations[0]) << iterations[1] << " with overlap";
}

TEST(LinearSolver, AutoSolvesIterativelyWhereTheFactorWouldExceedTheMemoryLimit)
{
  // Issue 15: auto chooses by the predicted factor: within the limit a factorization; above it
  // the iterative back-end (its matrix and a Krylov basis shrunk to the limit), which solves;
  // the next analysis without the limit factorizes again.
  if (!LinearBackendAvailable(LinearBackend::Iterative))
  {
    GTEST_SKIP() << "PETSc is not built in";
  }
  const int side = 200;
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  const Eigen::VectorXd b = WaveRightHandSide(a.cols());
  std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Auto);
  ASSERT_TRUE(s);
  s->SetSaddlePointBlocks(side * side);
  ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
  EXPECT_FALSE(s->Iterative());
  std::unique_ptr<LinearSolver> mumps = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Mumps);
  ASSERT_TRUE(mumps);
  ASSERT_EQ(mumps->Analyse(a, 0.0), LinearStatus::Ok) << mumps->Message();
  // Just below either factor (Eigen's, MUMPS's; at this size the matrix and the smallest
  // Krylov basis take about 0.9 of the factor).
  const double limit = 0.9 * std::min(s->PredictedBytes(), mumps->PredictedBytes());
  EXPECT_EQ(mumps->Analyse(a, limit), LinearStatus::TooLarge);
  ASSERT_EQ(s->Analyse(a, limit), LinearStatus::Ok) << s->Message() << " at " << limit;
  EXPECT_TRUE(s->Iterative());
  EXPECT_LE(s->PredictedBytes(), limit);
  EXPECT_NE(s->Name().find("memory limit"), std::string::npos) << s->Name();
  ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
  EXPECT_EQ(s->NegativeEigenvalues(), -1);
  s->SetSolveTolerance(1e-8);
  Eigen::VectorXd x = b;
  ASSERT_TRUE(s->Solve(x)) << s->Message();
  EXPECT_LE((b - a.selfadjointView<Eigen::Lower>() * x).norm(), 1e-8 * b.norm());
  EXPECT_GT(s->KrylovIterations(), 1);
  ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
  EXPECT_FALSE(s->Iterative());
  ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
  EXPECT_EQ(s->NegativeEigenvalues(), side * side / 4);
}

TEST(LinearSolver, PetscFactorizesWithMumpsAmfOrdering)
{
  // PETSc's MUMPS, the PETSc back-end's default, orders by AMF as our own MUMPS does (PETSc
  // 3.18 on one rank would otherwise leave MUMPS its automatic choice: PORD above 10,000
  // unknowns when the multipliers' diagonal is not empty, as in a shifted Newton system, and
  // its analysis is several times slower), and tells its predicted operations; the
  // factorization solves to the round-off with the right inertia.
  if (!LinearBackendAvailable(LinearBackend::Petsc))
  {
    GTEST_SKIP() << "PETSc is not built in";
  }
  const int side = 120;
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  std::unique_ptr<LinearSolver> s = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Petsc);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
  ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
  EXPECT_NE(s->Name().find("(MUMPS, AMF ordering)"), std::string::npos) << s->Name();
  EXPECT_GT(s->PredictedFlops(), 0.0);
  EXPECT_EQ(s->NegativeEigenvalues(), side * side / 4);
  const double residual = SolveResidual(*s, a, WaveRightHandSide(a.cols()));
  EXPECT_GE(residual, 0.0);
  EXPECT_LT(residual, 1e-11);
}

TEST(LinearSolver, MixedPrecisionSolvesToDoubleAccuracyInHalfTheMemory)
{
  // mumps-mixed: MUMPS's factor in single precision (half the predicted memory of double's), the
  // same inertia on a well-conditioned saddle point, and solves refined in double to double's
  // round-off; its preconditioner solve (unrefined) only to single precision.
  if (!LinearBackendAvailable(LinearBackend::MumpsMixed))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  const int side = 160;
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  std::unique_ptr<LinearSolver> mixed =
    MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::MumpsMixed);
  std::unique_ptr<LinearSolver> full =
    MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Mumps);
  ASSERT_TRUE(mixed && full);
  mixed->SetSaddlePointBlocks(side * side);
  ASSERT_EQ(mixed->Analyse(a, 0.0), LinearStatus::Ok) << mixed->Message();
  ASSERT_EQ(full->Analyse(a, 0.0), LinearStatus::Ok) << full->Message();
  // The factor's reals take half the bytes; MUMPS's estimate also counts its integer arrays,
  // the same in either precision (0.68 of double's here, 0.59 at 800,000 unknowns).
  EXPECT_LT(mixed->PredictedBytes(), 0.75 * full->PredictedBytes());
  EXPECT_GT(mixed->PredictedBytes(), 0.4 * full->PredictedBytes());
  ASSERT_EQ(mixed->Factorize(a), LinearStatus::Ok) << mixed->Message();
  EXPECT_NE(mixed->Name().find("single precision"), std::string::npos) << mixed->Name();
  EXPECT_EQ(mixed->NegativeEigenvalues(), side * side / 4);
  const Eigen::VectorXd b = WaveRightHandSide(a.cols());
  auto backward = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd r = b - a.selfadjointView<Eigen::Lower>() * x;
    return r.lpNorm<Eigen::Infinity>() / (1.0 + x.lpNorm<Eigen::Infinity>());
  };
  Eigen::VectorXd x = b, p = b;
  ASSERT_TRUE(mixed->Solve(x)) << mixed->Message();
  EXPECT_LT(backward(x), 1e-11);
  ASSERT_TRUE(mixed->Precondition(p)) << mixed->Message();
  EXPECT_GT(backward(p), 1e-10) << "the preconditioner's solve was refined";
  EXPECT_LT(backward(p), 1e-4);
  EXPECT_EQ(mixed->Name().find("too slowly"), std::string::npos) << "it fell back to double";
}

TEST(LinearSolver, AutoFactorizesHeavyFactorsInSinglePrecision)
{
  // Auto: where Eigen's factor is heavy (more than 5,000 operations per unknown), MUMPS; in
  // single precision refined in double where Eigen predicts more than MixedBytes (here 0 and
  // "never", on the same matrix), with the inertia of a stable saddle point and solves to
  // double's round-off either way; and a light factor stays Eigen's whatever the limit.
  if (!LinearBackendAvailable(LinearBackend::MumpsMixed))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  const int side = 260; // 5,700 operations per unknown (200: 4,300)
  const SymmetricMatrix a = GridSaddlePoint(side, 1.0, 1e-10);
  std::unique_ptr<LinearSolver> eigen =
    MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Eigen);
  ASSERT_EQ(eigen->Analyse(a, 0.0), LinearStatus::Ok);
  ASSERT_GT(eigen->PredictedFlops(), 5000.0 * a.cols()) << "not a heavy factor for auto";
  Eigen::VectorXd b(a.cols());
  for (Eigen::Index i = 0; i < b.size(); ++i)
  {
    b[i] = std::cos(0.23 * static_cast<double>(i)) - 0.25;
  }
  // One auto solver on one matrix: the choice (single precision or not), the inertia, a solve
  // to 1e-10, and the preconditioner's solve: above `unrefined` of residual where single
  // precision factorizes (it is not refined), below it where double does.
  auto expectAuto = [](std::unique_ptr<LinearSolver> s, const SymmetricMatrix& m, int primal,
                      const Eigen::VectorXd& rhs, bool single, double unrefined) {
    ASSERT_TRUE(s);
    s->SetSaddlePointBlocks(primal);
    ASSERT_EQ(s->Analyse(m, 0.0), LinearStatus::Ok) << s->Message();
    ASSERT_EQ(s->Factorize(m), LinearStatus::Ok) << s->Message();
    EXPECT_EQ(s->Name().find("refined in double") != std::string::npos, single) << s->Name();
    EXPECT_EQ(s->NegativeEigenvalues(), primal / 4);
    auto residual = [&](const Eigen::VectorXd& x) {
      const Eigen::VectorXd r = rhs - m.selfadjointView<Eigen::Lower>() * x;
      return r.lpNorm<Eigen::Infinity>() / (1.0 + x.lpNorm<Eigen::Infinity>());
    };
    Eigen::VectorXd x = rhs;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    EXPECT_LT(residual(x), 1e-10);
    Eigen::VectorXd p = rhs;
    ASSERT_TRUE(s->Precondition(p)) << s->Message();
    EXPECT_EQ(residual(p) > unrefined, single);
  };
  for (const double limit : { 0.0, 1e300 })
  {
    SCOPED_TRACE(limit == 0.0 ? "every factor in single precision" : "none");
    expectAuto(MakeAutoIndefiniteSolver(limit, HeavyUnknowns), a, side * side, b, limit == 0.0,
      1e-9);
  }
  // A light factor (a 40 x 40 grid, 2,000 unknowns) is Eigen's even with the limit at 0: its
  // factorization leaves the residual of double's round-off in the preconditioner's solve too.
  // With HeavyUnknowns below its size it is MUMPS's in single precision without asking Eigen.
  const SymmetricMatrix small = GridSaddlePoint(40, 1.0, 1e-10);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(small.cols());
  for (const double heavyUnknowns : { HeavyUnknowns, 1000.0 })
  {
    SCOPED_TRACE("heavy from " + std::to_string(heavyUnknowns) + " unknowns");
    expectAuto(
      MakeAutoIndefiniteSolver(heavyUnknowns == HeavyUnknowns ? 0.0 : MixedBytes, heavyUnknowns),
      small, 40 * 40, ones, heavyUnknowns < small.cols(), 1e-12);
  }
}

TEST(LinearSolver, MixedPrecisionFallsBackToGmresAndToDouble)
{
  // Saddle points whose tangent curvatures are 1e-10 to 1e-9 of their diagonal: the
  // single-precision factor (of the matrix with its floor of 1e-6 on the diagonal) leaves those
  // modes almost unsolved and iterative refinement stalls on them (from 3e-7 to 1e-7 in two
  // steps). GMRES preconditioned by the single factor finishes those solves, to the round-off,
  // without a double factorization, the inertia unchanged. An entry beyond single precision's
  // range (1e39) is factorized in double, with double's inertia and solves, and the next
  // factorization of a matrix within range is single precision's again.
  if (!LinearBackendAvailable(LinearBackend::MumpsMixed))
  {
    GTEST_SKIP() << "MUMPS is not built in";
  }
  for (const int blocks : { 1, 15 })
  {
    SCOPED_TRACE(std::to_string(blocks) + " soft modes");
    // Each block: x, y primal, [[1, 1 - e], [1 - e, 1]], and the constraint x + y; its soft
    // mode (1, -1) has the curvature 2 e.
    const int n = 3 * blocks;
    SymmetricMatrix a(n, n);
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd b(n);
    for (int k = 0; k < blocks; ++k)
    {
      const double e = 1e-10 * (1.0 + 0.6 * k);
      const int x = 2 * k, y = 2 * k + 1, c = 2 * blocks + k;
      t.insert(t.end(),
        { { x, x, 1.0 }, { y, x, 1.0 - e }, { y, y, 1.0 }, { c, x, 1.0 }, { c, y, 1.0 } });
      b[x] = 1.0; // a component along the soft mode
      b[y] = 0.0;
      b[c] = 0.5;
    }
    a.setFromTriplets(t.begin(), t.end());
    std::unique_ptr<LinearSolver> s =
      MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::MumpsMixed);
    ASSERT_TRUE(s);
    s->SetSaddlePointBlocks(2 * blocks);
    ASSERT_EQ(s->Analyse(a, 0.0), LinearStatus::Ok) << s->Message();
    ASSERT_EQ(s->Factorize(a), LinearStatus::Ok) << s->Message();
    EXPECT_EQ(s->NegativeEigenvalues(), blocks);
    Eigen::VectorXd x = b;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    const Eigen::MatrixXd dense = Eigen::MatrixXd(a).selfadjointView<Eigen::Lower>();
    EXPECT_LT((dense * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * x.lpNorm<Eigen::Infinity>());
    EXPECT_EQ(s->Name().find("did not serve"), std::string::npos) << s->Name();
  }
  SymmetricMatrix big(3, 3), small(3, 3);
  std::vector<Eigen::Triplet<double>> t = { { 0, 0, 1e39 }, { 1, 1, 1.0 }, { 2, 0, 1.0 },
    { 2, 1, 1.0 } };
  big.setFromTriplets(t.begin(), t.end());
  t[0] = { 0, 0, 2.0 };
  small.setFromTriplets(t.begin(), t.end());
  std::unique_ptr<LinearSolver> s =
    MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::MumpsMixed);
  ASSERT_TRUE(s);
  s->SetSaddlePointBlocks(2);
  ASSERT_EQ(s->Analyse(big, 0.0), LinearStatus::Ok) << s->Message();
  ASSERT_EQ(s->Factorize(big), LinearStatus::Ok) << s->Message();
  EXPECT_NE(s->Name().find("did not serve"), std::string::npos) << s->Name();
  EXPECT_EQ(s->NegativeEigenvalues(), 1);
  const Eigen::Vector3d b(1.0, 2.0, 3.0);
  for (const SymmetricMatrix* a : { &big, &small })
  {
    if (a == &small)
    {
      ASSERT_EQ(s->Factorize(small), LinearStatus::Ok) << s->Message();
      EXPECT_EQ(s->Name().find("did not serve"), std::string::npos) << s->Name();
      EXPECT_EQ(s->NegativeEigenvalues(), 1);
    }
    Eigen::VectorXd x = b;
    ASSERT_TRUE(s->Solve(x)) << s->Message();
    const Eigen::Matrix3d dense = Eigen::MatrixXd(*a).selfadjointView<Eigen::Lower>();
    const double scale = 1.0 + x.lpNorm<Eigen::Infinity>();
    EXPECT_LT((dense * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * scale);
  }
}

TEST(FoamTopology, UndoT1RestoresTheNetworkExactly)
{
  // Flips of random films, free and periodic, each undone from its local snapshot: the very same
  // network (also after the caller changed the neighbours' bulges, as the batch policy does).
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = Voronoi(b, 120, 12);
    ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(200, 0.05)).converged);
    const Mesh original = m;
    std::mt19937_64 random(4);
    int made = 0;
    for (int k = 0; k < 300; ++k)
    {
      const Index e = static_cast<Index>(random() % m.NumberOfFilms());
      T1Undo undo;
      if (T1Flip(m, e, 0.07, &undo) != T1Refusal::Done)
      {
        continue;
      }
      ++made;
      ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
      for (Index f : undo.film5)
      {
        m.bulges[f] += 0.1;
      }
      EXPECT_FALSE(SameNetwork(m, original));
      UndoT1(m, undo);
      std::string why;
      ASSERT_TRUE(SameNetwork(m, original, &why)) << "film " << e << ": " << why;
    }
    EXPECT_GT(made, 100);
  }
}

namespace
{
/** The film that may flip whose first junction is nearest p. */
Index FilmNearest(const Mesh& m, Vec2 p)
{
  Index best = None;
  double nearest = 1e300;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 q = m.junctions[m.Origin(2 * e)].pos;
    const double d = std::hypot(q.x - p.x, q.y - p.y);
    if (d < nearest && CheckT1(m, e) == T1Refusal::Done)
    {
      nearest = d;
      best = e;
    }
  }
  return best;
}

/** The mean of the junctions' positions. */
Vec2 Centre(const Mesh& m)
{
  Vec2 centre{ 0.0, 0.0 };
  for (const auto& j : m.junctions)
  {
    centre.x += j.pos.x / m.NumberOfJunctions();
    centre.y += j.pos.y / m.NumberOfJunctions();
  }
  return centre;
}

/** The film of a relaxed network nearest its middle that may flip. */
Index MiddleFilm(const Mesh& m)
{
  return FilmNearest(m, Centre(m));
}
} // namespace

TEST(SaddlePoint, PatchRelaxationMovesOnlyThePatch)
{
  // A flip in a relaxed network, then the cells within 3 rings relaxed with the rest held:
  // everything outside exactly as it was, the patch in equilibrium (its moving junctions at 120
  // degrees, its cells at their targets but one, whose pressure is held, where the patch's films
  // do not reach the atmosphere); and the whole network relaxed from there reaches the same
  // equilibrium as from the flip directly.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 300, b == Boundary::Free ? 4 : 8, 0.0, 0);
    const Index e = MiddleFilm(m);
    ASSERT_NE(e, None);
    ASSERT_EQ(T1Flip(m, e, 0.1), T1Refusal::Done);
    const Mesh flipped = m;
    NewtonOptions o = foamtest::Newton(100, 0.0);
    const std::vector<char> patch = PatchAround(m, { e }, 3);
    int inside = 0;
    for (char c : patch)
    {
      inside += c;
    }
    EXPECT_GT(inside, 10);
    EXPECT_LT(inside, m.NumberOfCells() / 2);
    const PatchResult p = RelaxPatch(m, o, patch, 30);
    ASSERT_TRUE(p.converged) << p.iterations << " iterations";
    EXPECT_GT(p.factorizations, 0);
    auto moves = [&](Index v) {
      Index h = m.junctions[v].halfEdge;
      bool all = true;
      for (int k = 0; k < 3; ++k, h = m.NextAround(h))
      {
        all = all && (m.IsGhost(m.Face(h)) || patch[m.Face(h)]);
      }
      return all;
    };
    int moved = 0, offTarget = 0;
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      if (!moves(v))
      {
        EXPECT_EQ(m.junctions[v].pos.x, flipped.junctions[v].pos.x) << "junction " << v;
        EXPECT_EQ(m.junctions[v].pos.y, flipped.junctions[v].pos.y) << "junction " << v;
        continue;
      }
      moved += m.junctions[v].pos.x != flipped.junctions[v].pos.x;
      double a[3];
      JunctionAngles(m, v, a);
      for (double x : a)
      {
        EXPECT_LT(std::abs(x - TwoPiOverThree), 0.1 * o.angleTolerance) << "junction " << v;
      }
    }
    EXPECT_GT(moved, 4);
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      const bool in = m.IsGhost(f) || patch[f];
      for (Index k = 0; k < m.NumberOfFilms() && !in; ++k)
      {
        if (m.Face(2 * k) == f || m.Face(2 * k + 1) == f)
        {
          EXPECT_EQ(m.bulges[k], flipped.bulges[k]) << "film " << k;
        }
      }
      if (!m.IsGhost(f) && !patch[f])
      {
        EXPECT_EQ(m.cells[f].pressure, flipped.cells[f].pressure) << "cell " << f;
      }
      if (!m.IsGhost(f) && patch[f])
      {
        offTarget += !(std::abs(AreaResidual(m, f)) <= 0.1 * o.areaTolerance);
      }
    }
    EXPECT_LE(offTarget, 1);
    // The whole network from the patch's state and from the flip: one equilibrium.
    Mesh direct = flipped;
    const EquilibriumReport rp = RelaxNewton(m, Tight(NewtonMethod::SaddlePoint));
    const EquilibriumReport rd = RelaxNewton(direct, Tight(NewtonMethod::SaddlePoint));
    ASSERT_TRUE(rp.converged) << rp.ToString();
    ASSERT_TRUE(rd.converged) << rd.ToString();
    ExpectSameEquilibrium(m, direct);
    std::cout << BoundaryName(b) << ": patch of " << inside << " cells, " << p.unknowns
              << " unknowns, " << p.iterations << " iterations; then " << rp.sweeps
              << " iterations, from the flip " << rd.sweeps << "\n";
  }
}

TEST(SaddlePoint, PatchPartsRelaxOneByOne)
{
  // Two flips far apart: the patch around them has two parts, which share no unknown.
  // RelaxPatchParts relaxes each on its own (a part that does not converge is restored alone),
  // so it must give exactly what RelaxPatch gives on one part and then on the other.
  int converged = 0;
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 1000, 4, 0.0, 0);
    const Vec2 c = Centre(m);
    double left = 1e300, right = -1e300;
    for (const auto& j : m.junctions)
    {
      left = std::min(left, j.pos.x);
      right = std::max(right, j.pos.x);
    }
    const double reach = 0.25 * (right - left); // half the width apart (on a torus both ways)
    const Index e1 = FilmNearest(m, { c.x - reach, c.y });
    const Index e2 = FilmNearest(m, { c.x + reach, c.y });
    ASSERT_NE(e1, None);
    ASSERT_NE(e2, None);
    ASSERT_EQ(T1Flip(m, e1, 0.1), T1Refusal::Done);
    ASSERT_EQ(T1Flip(m, e2, 0.1), T1Refusal::Done);
    const NewtonOptions o = foamtest::Newton(100, 0.0);
    Mesh oneByOne = m;
    const PatchResult p = RelaxPatchParts(m, o, PatchAround(m, { e1, e2 }, 3), 30);
    EXPECT_EQ(p.parts, 2);
    int alone = 0, factorizations = 0;
    for (Index e : { e1, e2 })
    {
      const PatchResult q = RelaxPatch(oneByOne, o, PatchAround(oneByOne, { e }, 3), 30);
      alone += q.converged;
      factorizations += q.factorizations;
    }
    EXPECT_EQ(p.partsConverged, alone);
    EXPECT_EQ(p.converged, alone == 2);
    EXPECT_EQ(p.factorizations, factorizations);
    std::string why;
    EXPECT_TRUE(SameNetwork(m, oneByOne, &why)) << why;
    converged += alone;
  }
  EXPECT_GE(converged, 2); // else the parts were hardly relaxed
}

TEST(SaddlePoint, PatchStopsWhereAFilmCollapses)
{
  // The longest film of a relaxed cluster, flipped: its new film has no equilibrium (the old
  // topology was one) and shrinks. With T_dist, the patch stops once it is below T_dist / 4 and
  // keeps that state, for the film to flip back; without, it cannot converge and is restored.
  Mesh m = WarmFrame(Boundary::Free, 300, 4, 0.0, 0);
  Index e = None;
  for (Index k = 0; k < m.NumberOfFilms(); ++k)
  {
    const bool inner = !m.IsGhost(m.Face(2 * k)) && !m.IsGhost(m.Face(2 * k + 1));
    if (inner && CheckT1(m, k) == T1Refusal::Done &&
      (e == None || Norm(m.Chord(2 * k)) > Norm(m.Chord(2 * e))))
    {
      e = k;
    }
  }
  ASSERT_NE(e, None);
  ASSERT_EQ(T1Flip(m, e, 0.1), T1Refusal::Done);
  const Mesh flipped = m;
  const std::vector<char> patch = PatchAround(m, { e }, 2);
  const double distance = 0.05;
  const PatchResult p = RelaxPatch(m, foamtest::Newton(100, distance), patch, 30);
  EXPECT_FALSE(p.converged);
  EXPECT_TRUE(p.collapsed);
  EXPECT_LT(p.iterations, 30);
  EXPECT_LT(Norm(m.Chord(2 * e)), 0.25 * distance);
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  EXPECT_FALSE(SameNetwork(m, flipped));
  Mesh without = flipped;
  const PatchResult q = RelaxPatch(without, foamtest::Newton(100, 0.0), patch, 30);
  EXPECT_FALSE(q.converged);
  EXPECT_FALSE(q.collapsed);
  std::string why;
  EXPECT_TRUE(SameNetwork(without, flipped, &why)) << why;
}

TEST(SaddlePoint, StateCopyRestoresAJunctionWrappedSinceItWasSaved)
{
  // A patch that converged wraps its junctions into the periodic rectangle; a residual patch may
  // then be undone. The junction must come back with its films' offsets, as it was.
  Mesh m = Voronoi(Boundary::Periodic, 60, 3);
  const Mesh before = m;
  StateCopy saved;
  saved.Save(m, true);
  Index v = 0;
  for (Index w = 0; w < m.NumberOfJunctions(); ++w)
  {
    v = m.junctions[w].pos.x < m.junctions[v].pos.x ? w : v;
  }
  // Across the left edge, a little down too, and wrapped back in.
  m.junctions[v].pos.x -= m.junctions[v].pos.x + 0.01 * m.lx;
  m.junctions[v].pos.y -= 0.001 * m.ly;
  m.WrapJunction(v);
  ASSERT_GT(m.junctions[v].pos.x, 0.5 * m.lx);
  saved.Restore(m);
  std::string why;
  EXPECT_TRUE(SameNetwork(m, before, &why)) << why;
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
}

/** Relaxes m with the patches around flips (the default) and `plain` without them, at T_dist d
 *  and tight tolerances: the two reports. */
std::pair<EquilibriumReport, EquilibriumReport> RelaxWithAndWithoutPatches(Mesh& m, Mesh& plain, double d)
{
  NewtonOptions o = Tight(NewtonMethod::SaddlePoint);
  o.t1.distance = d;
  o.residualPatches = false; // the patches around flips alone (residual patches: their own test)
  EXPECT_GT(o.t1.patchRings, 0);
  NewtonOptions without = o;
  without.t1.patchRings = 0;
  std::pair<EquilibriumReport, EquilibriumReport> out(RelaxNewton(m, o), RelaxNewton(plain, without));
  EXPECT_TRUE(out.first.converged) << out.first.ToString();
  EXPECT_TRUE(out.second.converged) << out.second.ToString();
  return out;
}

TEST(SaddlePoint, PatchesAroundFlipsReachTheSameWarmEquilibria)
{
  // Warm frames whose targets change enough for films to flip after the first convergence: with
  // the patches around the flips (the default) and without, the same flips and the same
  // equilibrium.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 600, 3, 0.05, b == Boundary::Free ? 1 : 3); // seeds with flips
    Mesh plain = m;
    const auto [rp, rn] = RelaxWithAndWithoutPatches(m, plain, 0.05);
    ASSERT_TRUE(rp.converged && rn.converged);
    EXPECT_GT(rp.patches, 0) << rp.ToString();
    EXPECT_EQ(rn.patches, 0);
    EXPECT_EQ(rp.t1Flips, rn.t1Flips);
    ExpectSameEquilibrium(m, plain);
    std::cout << BoundaryName(b) << ": with patches " << rp.ToString() << "\nwithout: " << rn.ToString() << "\n";
  }
}

/** The mean chord length of the films. */
double MeanFilmLength(const Mesh& m)
{
  double mean = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    mean += std::hypot(c.x, c.y) / m.NumberOfFilms();
  }
  return mean;
}

/** The batch schedule with T_dist 0.8 of the mean film length: in a relaxed network the films
 *  below 0.4 of the mean length are due at rest. */
T1Options BatchWithManyDueFilms(const Mesh& relaxed)
{
  T1Options o;
  o.schedule = T1Schedule::Batch;
  o.distance = 0.8 * MeanFilmLength(relaxed);
  return o;
}

TEST(SaddlePoint, AFlipLimitTakesTheShortestDueFilmsFirst)
{
  // A converged network with many due films (T_dist large enough): a limit of 5 flips exactly the
  // first five films that the unlimited batch flips, in the same order; the next call goes on.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh relaxed = WarmFrame(b, 300, 2, 0.0, 0);
    const T1Options o = BatchWithManyDueFilms(relaxed);
    Mesh limited = relaxed, unlimited = relaxed;
    T1Policy pl(o, limited, Gamma), pu(o, unlimited, Gamma);
    const IterationState converged{ 0, true, false };
    const int all = pu.Update(unlimited, converged);
    ASSERT_GT(all, 10) << "the case needs more due films";
    const std::vector<Index> order = pu.LastFlipped();
    ASSERT_EQ(pl.Update(limited, converged, 5), 5);
    ASSERT_EQ(pl.LastFlipped().size(), 5u);
    for (std::size_t k = 0; k < 5; ++k)
    {
      EXPECT_EQ(pl.LastFlipped()[k], order[k]) << "flip " << k;
    }
    EXPECT_TRUE(Validate(limited).Ok()) << Problems(Validate(limited));
    const int next = pl.Update(limited, converged, 5);
    EXPECT_GT(next, 0);
    EXPECT_LE(next, 5);
    EXPECT_EQ(pl.Batches(), 2);
    std::cout << BoundaryName(b) << ": " << all << " due films flipped at once; 5, then " << next << "\n";
  }
}

TEST(SaddlePoint, ASettledNetworkFlipsItsDueFilmsAsAConvergedOne)
{
  // The batch rule's states: before convergence only collapsing films flip (none in a relaxed
  // network); a settled network (T1Options::settledAngle) flips its due films as a converged one
  // does, the same films in the same order.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh relaxed = WarmFrame(b, 300, 2, 0.0, 0);
    const T1Options o = BatchWithManyDueFilms(relaxed);
    Mesh converged = relaxed, settled = relaxed, neither = relaxed;
    T1Policy pc(o, converged, Gamma), ps(o, settled, Gamma), pn(o, neither, Gamma);
    const int all = pc.Update(converged, IterationState{ 0, true, false, false });
    ASSERT_GT(all, 10) << "the case needs more due films";
    EXPECT_EQ(pn.Update(neither, IterationState{ 0, false, false, false }), 0);
    EXPECT_EQ(ps.Update(settled, IterationState{ 0, false, false, true }), all);
    EXPECT_EQ(ps.LastFlipped(), pc.LastFlipped());
    std::string differ;
    EXPECT_TRUE(SameNetwork(settled, converged, &differ)) << differ;
  }
}

namespace
{
/** A 1-D chain of n springs with a soft end, as a symmetric tridiagonal matrix (lower triangle):
 *  diagonal d[i], off-diagonals -1. */
SymmetricMatrix Chain(const std::vector<double>& d)
{
  const int n = static_cast<int>(d.size());
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
  {
    t.emplace_back(i, i, d[i]);
    if (i + 1 < n)
    {
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  SymmetricMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}
} // namespace

TEST(LinearSolver, GmresWithAShiftedFactorizationSolvesAndSeesALostInertia)
{
  // A = the chain with diagonal 2 (positive definite, its smallest eigenvalue about 1e-3 for 100
  // unknowns); M = A + 0.1 I factorized. GMRES on A with M^-1 on the right reaches 1e-10 of the
  // residual in a few iterations (the soft modes are few), with the direct solution, and every
  // Ritz value of A M^-1 in (0, 1]. A - 0.01 I has lost a positive eigenvalue that M still has:
  // a Ritz value with a negative real part says so. The exact factorization as preconditioner:
  // one iteration, Ritz value 1.
  const int n = 100;
  const SymmetricMatrix a = Chain(std::vector<double>(n, 2.0));
  const SymmetricMatrix shifted = Chain(std::vector<double>(n, 2.1));
  const SymmetricMatrix lost = Chain(std::vector<double>(n, 1.99));
  std::unique_ptr<LinearSolver> m = MakeLinearSolver(MatrixKind::Indefinite);
  ASSERT_EQ(m->Analyse(shifted, 0.0), LinearStatus::Ok);
  ASSERT_EQ(m->Factorize(shifted), LinearStatus::Ok) << m->Message();
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i)
  {
    b[i] = std::sin(0.37 * i) + 0.5;
  }
  const Eigen::MatrixXd dense = Eigen::MatrixXd(a).selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd direct = dense.ldlt().solve(b);
  Eigen::VectorXd x;
  const KrylovResult k = PreconditionedGmres(a, *m, b, x, 1e-10, 60);
  ASSERT_TRUE(k.solved);
  EXPECT_LE(k.residual, 1e-10);
  EXPECT_LT(k.iterations, 40) << "the shifted factorization did not precondition";
  EXPECT_GT(k.iterations, 1);
  EXPECT_LT((dense * x - b).norm(), 1e-9 * b.norm());
  EXPECT_LT((x - direct).norm(), 1e-6 * direct.norm());
  EXPECT_GT(k.smallestRitz, 0.0);

  Eigen::VectorXd y;
  const KrylovResult saddle = PreconditionedGmres(lost, *m, b, y, 1e-10, 60);
  ASSERT_TRUE(saddle.solved);
  EXPECT_LT(saddle.smallestRitz, 0.0) << "A - 0.01 I has a negative eigenvalue M has not";
  std::cout << "shifted: " << k.iterations << " iterations, smallest Ritz value " << k.smallestRitz
            << "; lost inertia: " << saddle.iterations << ", " << saddle.smallestRitz << "\n";
  // Asked to stop at a Ritz value below -0.01: the lost inertia is seen sooner, and the
  // positive definite A goes on as before.
  auto apply = [&](Eigen::VectorXd& r) { return m->Solve(r); };
  const KrylovResult early = PreconditionedGmres(lost, apply, b, y, 1e-10, 60, -0.01);
  EXPECT_LT(early.iterations, saddle.iterations);
  EXPECT_LT(early.smallestRitz, -0.01);
  const KrylovResult same = PreconditionedGmres(a, apply, b, y, 1e-10, 60, -0.01);
  EXPECT_EQ(same.iterations, k.iterations);
  EXPECT_LT((y - x).norm(), 1e-12 * x.norm());
  std::cout << "stopped at a Ritz value below -0.01: " << early.iterations << " iterations, "
            << early.smallestRitz << "\n";

  std::unique_ptr<LinearSolver> exact = MakeLinearSolver(MatrixKind::Indefinite);
  ASSERT_EQ(exact->Analyse(a, 0.0), LinearStatus::Ok);
  ASSERT_EQ(exact->Factorize(a), LinearStatus::Ok);
  Eigen::VectorXd z;
  const KrylovResult one = PreconditionedGmres(a, *exact, b, z, 1e-10, 60);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_NEAR(one.smallestRitz, 1.0, 1e-8);
  EXPECT_LT((z - direct).norm(), 1e-8 * direct.norm());
  // A zero right-hand side: x = 0 at once.
  const KrylovResult none = PreconditionedGmres(a, *m, Eigen::VectorXd::Zero(n), z, 1e-10, 60);
  EXPECT_TRUE(none.solved);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(z.norm(), 0.0);
}

namespace
{
/** Warm 600-cell frames whose films flip, free and periodic, relaxed with `o` and with `other`:
 *  both converge with flips, the same ones, to the same equilibrium; check(boundary, report
 *  with o, report with other) adds a test's own assertions. */
template <class Check>
void SameWarmEquilibria(const NewtonOptions& o, const NewtonOptions& other, Check&& check)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 600, 3, 0.05, b == Boundary::Free ? 1 : 3); // seeds with flips
    Mesh reference = m;
    const EquilibriumReport r = RelaxNewton(m, o);
    const EquilibriumReport ro = RelaxNewton(reference, other);
    ASSERT_TRUE(r.converged) << r.ToString();
    ASSERT_TRUE(ro.converged) << ro.ToString();
    EXPECT_GT(ro.t1Flips, 0) << "the case needs flips";
    EXPECT_EQ(r.t1Flips, ro.t1Flips);
    ExpectSameEquilibrium(m, reference);
    check(b, r, ro);
    std::cout << BoundaryName(b) << ": " << r.ToString() << " (" << r.chordSteps
              << " chord steps)\nthe other: " << ro.ToString() << " (" << ro.chordSteps
              << " chord steps)\n";
  }
}
NewtonOptions WarmOptions()
{
  NewtonOptions o = Tight(NewtonMethod::SaddlePoint);
  o.t1.distance = 0.05;
  return o;
}
} // namespace

namespace
{
/** SameWarmEquilibria with a default-on option of the chord steps and without it: steps of the
 *  kind `steps` counts happen only with it, with fewer factorizations, and no more analyses
 *  (fewer if `fewerAnalyses`). */
void ChordWithAndWithout(bool NewtonOptions::*option, int EquilibriumReport::*steps, bool fewerAnalyses)
{
  const NewtonOptions o = WarmOptions();
  ASSERT_TRUE(o.*option);
  NewtonOptions without = o;
  without.*option = false;
  SameWarmEquilibria(o, without, [&](Boundary, const EquilibriumReport& r, const EquilibriumReport& ro) {
    EXPECT_GT(r.*steps, 0);
    EXPECT_EQ(ro.*steps, 0);
    EXPECT_LT(r.factorizations, ro.factorizations);
    EXPECT_LE(r.analyses, ro.analyses);
    if (fewerAnalyses)
    {
      EXPECT_LT(r.analyses, ro.analyses) << "the analysis after the flips was not saved";
    }
  });
}
} // namespace

TEST(SaddlePoint, ChordStepsReachTheSameEquilibriaWithFewerFactorizations)
{
  // With chord steps (GMRES preconditioned by the last factorization; the default) and without
  // (every step factorizes): fewer factorizations with them (measured on the 10,000-cell warm
  // frame: 3 -> 2).
  ChordWithAndWithout(&NewtonOptions::chordSteps, &EquilibriumReport::chordSteps, false);
}

TEST(SaddlePoint, AFactorizationFromBeforeFlipsServesTheChordStepsAfterThem)
{
  // With chord steps across flips (the default) and without (the first step after a batch of
  // flips factorizes): the same flips and equilibrium, some chord steps made with a
  // factorization from before the flips, fewer factorizations and fewer analyses (measured on
  // the 10,000-cell warm frame: 2 -> 1 each).
  ChordWithAndWithout(
    &NewtonOptions::chordAcrossFlips, &EquilibriumReport::chordStepsAfterFlips, true);
}

TEST(SaddlePoint, ResidualPatchesReachTheSameWarmEquilibria)
{
  // With residual patches (the default: where a step leaves the residual concentrated, the cells
  // there relaxed first with the rest held) and without: the same flips and equilibrium, and
  // residual patches kept only with them (on the free frame; the periodic one's residual stays
  // spread).
  const NewtonOptions o = WarmOptions();
  ASSERT_TRUE(o.residualPatches);
  NewtonOptions without = o;
  without.residualPatches = false;
  int kept = 0;
  SameWarmEquilibria(o, without, [&](Boundary, const EquilibriumReport& r, const EquilibriumReport& ro) {
    kept += r.residualPatches;
    EXPECT_EQ(ro.residualPatches, 0);
  });
  EXPECT_GT(kept, 0) << "no residual patch was made: the case no longer tests them";
}

TEST(SaddlePoint, AResidualPatchRelaxesOneDisturbedJunction)
{
  // An equilibrium with one junction moved by a fifth of the mean film length: after the first
  // Newton step the residual sits around that junction, a residual patch relaxes it there, and
  // the network returns to the same equilibrium as without residual patches.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 600, 3, 0.0, 0);
    NewtonOptions o = Tight(NewtonMethod::SaddlePoint);
    ASSERT_TRUE(RelaxNewton(m, o).converged);
    const Mesh relaxed = m;
    double mean = 0.0;
    for (Index e = 0; e < m.NumberOfFilms(); ++e)
    {
      const Vec2 c = m.Chord(2 * e);
      mean += std::hypot(c.x, c.y) / m.NumberOfFilms();
    }
    const Index v = m.NumberOfJunctions() / 2;
    m.junctions[v].pos.x += 0.2 * mean;
    Mesh plain = m;
    NewtonOptions without = o;
    without.residualPatches = false;
    const EquilibriumReport r = RelaxNewton(m, o);
    const EquilibriumReport rn = RelaxNewton(plain, without);
    ASSERT_TRUE(r.converged) << r.ToString();
    ASSERT_TRUE(rn.converged) << rn.ToString();
    EXPECT_GT(r.residualPatches, 0) << r.ToString();
    EXPECT_EQ(rn.residualPatches, 0);
    ExpectSameEquilibrium(m, plain);
    ExpectSameEquilibrium(m, relaxed);
    std::cout << BoundaryName(b) << ": " << r.ToString() << "\nwithout: " << rn.ToString() << "\n";
  }
}

TEST(SaddlePoint, BatchesOfASettledNetworkReachTheSameWarmEquilibria)
{
  // Warm frames whose films flip after the first convergence: with the batches once the network
  // has settled (the default) and only at convergence (settledAngle 0), in no more
  // factorizations.
  const NewtonOptions o = WarmOptions();
  ASSERT_GT(o.t1.settledAngle, 0.0);
  NewtonOptions atConvergence = o;
  atConvergence.t1.settledAngle = 0.0;
  SameWarmEquilibria(o, atConvergence, [](Boundary, const EquilibriumReport& r, const EquilibriumReport& ro) {
    EXPECT_LE(r.factorizations, ro.factorizations);
  });
}

TEST(SaddlePoint, LargeFlipBatchesAreFlippedInPatchedChunks)
{
  // A relaxed frame, its targets changed by 20 %, relaxed with T_dist 0.3 of the mean film
  // length: after a convergence more films are due than a patch takes. With patches (the
  // default) they flip in chunks of at most 16, each chunk's patch relaxed before the next is
  // chosen; without, in one batch. Both reach an equilibrium of their topology (measured: 14
  // against 22 factorizations free, 10 against 23 periodic).
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m = WarmFrame(b, 600, b == Boundary::Free ? 3 : 4, 0.2, 11);
    Mesh plain = m;
    const auto [rp, rn] = RelaxWithAndWithoutPatches(m, plain, 0.3 * MeanFilmLength(m));
    ASSERT_TRUE(rp.converged && rn.converged);
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
    EXPECT_GT(rn.t1LargestConvergedBatch, 16) << "the case needs a larger batch: " << rn.ToString();
    EXPECT_LE(rp.t1LargestConvergedBatch, 16) << rp.ToString();
    EXPECT_GE(rp.patches, 2) << rp.ToString();
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        EXPECT_LT(std::abs(AreaResidual(m, f)), Tight(NewtonMethod::SaddlePoint).areaTolerance) << "cell " << f;
      }
    }
    std::cout << BoundaryName(b) << ": with patches " << rp.ToString() << "\nwithout: " << rn.ToString() << "\n";
  }
}

namespace
{
/** A staged relaxation's end: converged without Levenberg-Marquardt, valid, its targets those of
 *  the start (the stages' own targets undone) and met to the tolerance. */
void ExpectStagedEquilibrium(const Mesh& start, const Mesh& m, const EquilibriumReport& r, double tolerance)
{
  EXPECT_FALSE(r.fallback) << r.ToString();
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    EXPECT_EQ(m.cells[f].targetArea, start.cells[f].targetArea) << "cell " << f;
    EXPECT_LT(std::abs(AreaResidual(m, f)), tolerance) << "cell " << f;
  }
  std::cout << r.ToString() << "\n";
}

/** A 300-cell Poisson-Voronoi torus with log-normal targets of this spread, relaxed with flips
 *  (T_dist 0.05): checks that it reached its targets without Levenberg-Marquardt and returns
 *  how many target stages that took (-1: not converged). */
int StagesOnTorus(std::uint64_t seed, double spread, int iterations = 200, bool residualPatches = true,
  EquilibriumReport* report = nullptr)
{
  const Mesh start = Voronoi(Boundary::Periodic, 300, seed, 0, spread);
  Mesh m = start;
  NewtonOptions o = foamtest::Newton(iterations, 0.05);
  o.residualPatches = residualPatches;
  const EquilibriumReport r = RelaxNewton(m, o);
  if (report)
  {
    *report = r;
  }
  EXPECT_TRUE(r.converged) << r.ToString();
  if (!r.converged)
  {
    return -1;
  }
  ExpectStagedEquilibrium(start, m, r, o.areaTolerance);
  return r.stages;
}
} // namespace

TEST(SaddlePoint, FarTargetsAreReachedInStages)
{
  // Polydisperse targets (spread 1, seed 2) on a Poisson-Voronoi torus: the saddle point alone
  // fails from the raw start; with the default recovery it reaches the targets in stages from the
  // start's own areas, without Levenberg-Marquardt, to the tolerances. (Spread 0.5, seed 1 was
  // the case until stiff steps changed the pressures by the gradient alone: the saddle point
  // alone then reaches its targets in 47 iterations.)
  const Mesh start = Voronoi(Boundary::Periodic, 300, 2, 0, 1.0);
  Mesh alone = start, staged = start;
  NewtonOptions o = foamtest::Newton(200, 0.05);
  o.fallback = false;
  const EquilibriumReport ra = RelaxNewton(alone, o);
  EXPECT_FALSE(ra.converged) << "the case no longer needs stages: " << ra.ToString();
  EXPECT_EQ(ra.stages, 0);
  o.fallback = true;
  const EquilibriumReport rs = RelaxNewton(staged, o);
  ASSERT_TRUE(rs.converged) << rs.ToString();
  EXPECT_EQ(rs.stages, 4) << rs.ToString();
  ExpectStagedEquilibrium(start, staged, rs, o.areaTolerance);
}

TEST(SaddlePoint, ACellThatLoopsAtEveryTrialIsRepairedAtOnce)
{
  // Log-normal targets of spread 1 on a 300-cell Poisson-Voronoi torus (seed 1): on the way, some
  // cell loops at every trial step, however large the shift. Growing the shift to its limit
  // (ten factorizations) before the repair left one of the four target stages unconverged (it
  // was made again in half the step: 5 stages); refusing after two shifts in a row and
  // repairing at once, all four stages converge.
  EXPECT_EQ(StagesOnTorus(1, 1.0), 4);
}

TEST(SaddlePoint, CellsThatLoopInARefusedResidualPatchAreRepaired)
{
  // Such a torus (spread 1, seed 22): some of its looping cells are met first by a residual
  // patch, which is refused at them after a few small factorizations; they are repaired then
  // (EquilibriumReport::patchRepairs), and all four stages reach their targets. (Seed 1 was the
  // case until a patch stopped where a film collapses: its run then needs no such repair; seed
  // 10 until the generator numbered the cells along a Hilbert curve, seed 4 until the shift grew
  // only around the cells that cut a step short: 1 of seeds 1-30 is such a case now.)
  EquilibriumReport r;
  EXPECT_EQ(StagesOnTorus(22, 1.0, 200, true, &r), 4);
  EXPECT_GT(r.patchRepairs, 0) << r.ToString();
}

TEST(SaddlePoint, AStageThatFailsIsMadeAgainInHalfTheStep)
{
  // Log-normal targets of spread 1 on a 300-cell Poisson-Voronoi torus (seed 5), with 24 Newton
  // iterations per solve: a stage of a quarter of the way does not converge within them, is made
  // again in half the step from the last stage's end, and the rest follow, on the geometric path,
  // without Levenberg-Marquardt. Measured: with 18 to 26 iterations per solve, 9 to 5 stages
  // (16: no convergence); with 28 and more, the default four. (28 iterations were the case until
  // chord steps solved by GMRES; with 22 to 35 then, 11 to 5 stages. Until then the case was a
  // stage that diverged: spread 1 seed 1, then spread 1.6 seed 3, then spread 2 seed 7, each of
  // which the solver's later changes let converge. A stage that runs out of iterations takes the
  // same way back.) Measured without residual patches (NewtonOptions::residualPatches): with
  // them, each quarter stage converges within 24 iterations.
  EXPECT_GT(StagesOnTorus(5, 1.0, 24, false), 4) << "no stage failed: the case no longer tests the halving";
}

TEST(SaddlePoint, SmallCellsThatFlipsLeaveThreeSidedVanishAtOnce)
{
  // T1Options::t2Area: after flips, a cell with two or three sides and a target at or below it
  // vanishes (RemoveCell); a four-sided one with the same target stays, and without t2Area
  // nothing vanishes. The films are renumbered: the film a flip just made is still in
  // LastFlipped() (by its four cells), and so are the films of the removed cell's neighbours.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    Mesh m;
    Index three = None, four = None;
    for (std::uint64_t seed = 1; seed < 40 && (three == None || four == None); ++seed)
    {
      m = Voronoi(b, 300, seed);
      three = four = None;
      for (Index f = 0; f < m.NumberOfFaces(); ++f)
      {
        bool inner = !m.IsGhost(f);
        for (Index h = m.cells[f].halfEdge, s = h; inner;)
        {
          inner = !m.IsGhost(m.Face(Mesh::Twin(h)));
          h = m.Next(h);
          if (h == s)
          {
            break;
          }
        }
        if (inner && m.Sides(f) == 3 && three == None)
        {
          three = f;
        }
        if (inner && m.Sides(f) == 4 && four == None)
        {
          four = f;
        }
      }
    }
    ASSERT_NE(three, None) << "no network with an inner three-sided cell";
    ASSERT_NE(four, None);
    const std::int64_t threeId = m.cells[three].id, fourId = m.cells[four].id;
    m.cells[three].targetArea = 0.01;
    m.cells[four].targetArea = 0.01;
    double total = 0.0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      total += m.IsGhost(f) ? 0.0 : m.cells[f].targetArea;
    }

    T1Options o;
    o.schedule = T1Schedule::Batch;
    o.distance = 0.5 * MeanFilmLength(m);
    {
      Mesh off = m;
      T1Policy p(o, off, Gamma);
      EXPECT_EQ(p.RemoveSmallCells(off, 0), 0);
      EXPECT_EQ(off.NumberOfFaces(), m.NumberOfFaces());
    }
    o.t2Area = 0.05;
    T1Policy p(o, m, Gamma);
    // One flip first, far from the three-sided cell (the shortest due film elsewhere).
    const IterationState converged{ 0, true, false };
    ASSERT_EQ(p.Update(m, converged, 1), 1);
    ASSERT_EQ(p.LastFlipped().size(), 1u);
    const auto flippedCells = FilmCells(m, p.LastFlipped()[0]);
    const bool nearFlip = std::find(flippedCells.begin(), flippedCells.end(), threeId) != flippedCells.end();
    const Index faces = m.NumberOfFaces();
    // The three-sided cell's neighbours (they get its target).
    std::vector<std::int64_t> neighbours;
    const Index t3 = FindCell(m, threeId);
    ASSERT_NE(t3, None);
    ASSERT_EQ(m.Sides(t3), 3) << "the flip changed the three-sided cell: pick another case";
    for (Index h = m.cells[t3].halfEdge, s = h;;)
    {
      neighbours.push_back(m.cells[m.Face(Mesh::Twin(h))].id);
      h = m.Next(h);
      if (h == s)
      {
        break;
      }
    }

    EXPECT_EQ(p.RemoveSmallCells(m, 1), 1);
    EXPECT_EQ(p.T2(), 1);
    EXPECT_EQ(p.Lenses(), 0);
    EXPECT_EQ(m.NumberOfFaces(), faces - 1);
    EXPECT_EQ(FindCell(m, threeId), None);
    EXPECT_NE(FindCell(m, fourId), None) << "a four-sided cell does not vanish";
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
    double after = 0.0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      after += m.IsGhost(f) ? 0.0 : m.cells[f].targetArea;
    }
    EXPECT_NEAR(after, total, 1e-12 * total) << "the vanished cell's target goes to its neighbours";
    std::vector<std::array<std::int64_t, 4>> listed;
    for (Index e : p.LastFlipped())
    {
      ASSERT_LT(e, m.NumberOfFilms());
      listed.push_back(FilmCells(m, e));
    }
    if (!nearFlip)
    {
      EXPECT_NE(std::find(listed.begin(), listed.end(), flippedCells), listed.end())
        << "the flipped film is no longer listed";
    }
    for (std::int64_t id : neighbours)
    {
      const Index f = FindCell(m, id);
      ASSERT_NE(f, None);
      for (Index h = m.cells[f].halfEdge, s = h;;)
      {
        EXPECT_NE(std::find(p.LastFlipped().begin(), p.LastFlipped().end(), Mesh::FilmOf(h)),
          p.LastFlipped().end()) << "a film of neighbour " << id << " is not listed";
        h = m.Next(h);
        if (h == s)
        {
          break;
        }
      }
    }
    // Nothing else is small and three-sided: a second call removes nothing.
    EXPECT_EQ(p.RemoveSmallCells(m, 2), 0);
  }
}

namespace
{
/** A relaxed raw network (T1 on), its films then straightened and its pressures made equal:
 *  the fixed-topology start of the benchmarks (foam generate --straighten). */
std::pair<Mesh, Mesh> StraightenedEquilibrium(Boundary b, long long cells, std::uint64_t seed)
{
  Mesh relaxed = Voronoi(b, cells, seed);
  EXPECT_TRUE(RelaxNewton(relaxed, foamtest::Newton(400, 0.05)).converged);
  Mesh straight = relaxed;
  StraightenFilms(straight);
  return { relaxed, straight };
}
} // namespace

TEST(SaddlePoint, StartEstimateRecoversAStraightenedEquilibrium)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    auto [relaxed, m] = StraightenedEquilibrium(b, 300, 2);
    ASSERT_TRUE(EqualPressures(m));
    const Mesh before = m;
    const double straightError = Measure(m, SolveOptions{}).meanAngleError; // degrees
    ASSERT_TRUE(EstimateStartPressures(m, Gamma));
    EXPECT_FALSE(EqualPressures(m));
    // Every real cell obeys the turning identity sum_j (p_f - p_j) s_fj = 2 gamma (2 pi - n pi /
    // 3) with its arcs.
    double worst = 0.0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        worst = std::max(worst, std::abs(TurningResidual(m, f, Gamma)) / (2.0 * Gamma));
      }
    }
    std::cout << (m.IsPeriodic() ? "periodic" : "free") << ": turning identity off by " << worst << " rad\n";
    EXPECT_LT(worst, 1e-9);
    // The arcs obey Laplace-Young with these pressures (where an arc exists: sin(theta) <= 1;
    // BulgesFromPressures makes the others semicircles), the junctions are the start's, and the
    // held pressure (the ghost's, or a torus's last cell's) is kept.
    const Index held = m.IsPeriodic() ? m.NumberOfFaces() - 1 : m.ghost;
    EXPECT_EQ(m.cells[held].pressure, before.cells[held].pressure);
    int arcs = 0;
    for (Index h = 0; h < 2 * m.NumberOfFilms(); h += 2)
    {
      const Vec2 c = m.Chord(h);
      const double s = std::hypot(c.x, c.y) * (m.cells[m.Face(h)].pressure - m.cells[m.Face(h + 1)].pressure) / (4 * Gamma);
      if (std::abs(s) <= 1.0)
      {
        ++arcs;
        EXPECT_NEAR(LaplaceResidual(m, h, Gamma), 0.0, 1e-12);
      }
      else
      {
        EXPECT_NEAR(std::abs(m.bulges[h / 2]), Pi / 2, 1e-15);
      }
    }
    EXPECT_GT(arcs, 0.99 * m.NumberOfFilms());
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      ASSERT_EQ(m.junctions[v].pos.x, before.junctions[v].pos.x);
      ASSERT_EQ(m.junctions[v].pos.y, before.junctions[v].pos.y);
    }
    // The estimate is nearly the equilibrium: the junctions near 120 degrees, the pressures near
    // the relaxed network's (periodic: up to their mean).
    const double estimatedError = Measure(m, SolveOptions{}).meanAngleError;
    double meanE = 0.0, meanR = 0.0, spread = 0.0, off = 0.0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      meanE += m.IsPeriodic() ? m.cells[f].pressure / m.NumberOfFaces() : 0.0;
      meanR += m.IsPeriodic() ? relaxed.cells[f].pressure / m.NumberOfFaces() : 0.0;
    }
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      // Free: from the ghost's pressure; periodic: from the mean.
      spread = std::max(spread, std::abs(relaxed.cells[f].pressure - (m.IsPeriodic() ? meanR : relaxed.cells[held].pressure)));
      off = std::max(off, std::abs((m.cells[f].pressure - meanE) - (relaxed.cells[f].pressure - meanR)));
    }
    std::cout << (m.IsPeriodic() ? "periodic" : "free") << ": mean angle error " << straightError
              << " -> " << estimatedError << " deg; pressures off by at most " << off / spread
              << " of the relaxed network's spread\n";
    // The junctions of the straightened network are the equilibrium's, and so are the pressures
    // and arcs that follow from them.
    EXPECT_GT(straightError, 5.0);
    EXPECT_LT(estimatedError, 1e-6);
    EXPECT_LT(off / spread, 1e-9);
  }
}

TEST(SaddlePoint, StartEstimateOfATiledTorusIsTheTileEstimateRepeated)
{
  // 5 x 4 copies of a straightened periodic network (6,000 cells: the estimate's Jacobian is
  // then factorized by the supernodal Cholesky of the default back-end): every cell obeys the
  // turning identity, and the pressures are the single network's estimate, repeated in every
  // copy (the identities fix the pressures up to one constant, here the held last cell's).
  auto [relaxed, tile] = StraightenedEquilibrium(Boundary::Periodic, 300, 2);
  Mesh m;
  std::string error;
  ASSERT_TRUE(TilePeriodic(tile, 5, 4, m, &error)) << error;
  ASSERT_TRUE(EqualPressures(m));
  ASSERT_GE(m.NumberOfFaces(), 5000);
  ASSERT_TRUE(EstimateStartPressures(tile, Gamma));
  ASSERT_TRUE(EstimateStartPressures(m, Gamma));
  double worst = 0.0, apart = 0.0, spread = 0.0;
  const Index nf = tile.NumberOfFaces();
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    worst = std::max(worst, std::abs(TurningResidual(m, f, Gamma)) / (2.0 * Gamma));
    const Index base = f % nf;
    apart = std::max(apart, std::abs((m.cells[f].pressure - m.cells[nf - 1].pressure) -
                              (tile.cells[base].pressure - tile.cells[nf - 1].pressure)));
    spread = std::max(spread, std::abs(tile.cells[base].pressure - tile.cells[nf - 1].pressure));
  }
  std::cout << "turning identity off by " << worst << " rad; copies' pressures apart by " << apart
            << " (spread " << spread << ")\n";
  EXPECT_LT(worst, 1e-9);
  ASSERT_GT(spread, 0.0);
  EXPECT_LT(apart, 1e-9 * spread);
}

TEST(SaddlePoint, StartEstimateLeavesARawNetworkAsItIs)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    for (int lloyd : { 0, 10 })
    {
      Mesh m = Voronoi(b, 300, 3, lloyd);
      ASSERT_TRUE(EqualPressures(m));
      const Mesh before = m;
      EXPECT_FALSE(EstimateStartPressures(m, Gamma)) << "lloyd " << lloyd;
      for (Index f = 0; f < m.NumberOfFaces(); ++f)
      {
        ASSERT_EQ(m.cells[f].pressure, before.cells[f].pressure);
      }
      ASSERT_EQ(m.bulges, before.bulges);
      // Its solve is the one without the estimate, iteration for iteration.
      NewtonOptions off = foamtest::Newton(400, 0.05);
      off.startEstimate = false;
      Mesh a = before, c = before;
      const EquilibriumReport ra = RelaxNewton(a, foamtest::Newton(400, 0.05));
      const EquilibriumReport rc = RelaxNewton(c, off);
      EXPECT_FALSE(ra.startEstimated);
      EXPECT_EQ(ra.sweeps, rc.sweeps);
      EXPECT_EQ(ra.factorizations, rc.factorizations);
      EXPECT_EQ(Measure(a, SolveOptions{}).energy, Measure(c, SolveOptions{}).energy);
    }
  }
}

TEST(SaddlePoint, StartEstimateReachesTheSameFixedTopologyEquilibriumWithFewerFactorizations)
{
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    for (std::uint64_t seed : { 2, 4 })
    {
      auto [relaxed, straight] = StraightenedEquilibrium(b, 600, seed);
      NewtonOptions on = Tight(NewtonMethod::SaddlePoint, 200);
      NewtonOptions off = on;
      off.startEstimate = false;
      Mesh a = straight, c = straight;
      const EquilibriumReport ra = RelaxNewton(a, on);
      const EquilibriumReport rc = RelaxNewton(c, off);
      ASSERT_TRUE(ra.converged) << ra.ToString();
      EXPECT_TRUE(ra.startEstimated);
      EXPECT_FALSE(rc.startEstimated);
      std::cout << (b == Boundary::Free ? "free" : "periodic") << " seed " << seed << ": "
                << ra.sweeps << " iterations, " << ra.factorizations << " factorizations with the estimate, "
                << rc.sweeps << " and " << rc.factorizations << " without (" << (rc.converged ? "converged" : "not converged") << ")\n";
      ExpectSameEquilibrium(a, relaxed);
      if (rc.converged)
      {
        ExpectSameEquilibrium(a, c);
      }
      EXPECT_LT(ra.factorizations, rc.factorizations);
    }
  }
}

TEST(SaddlePoint, StartEstimateKeepsMajorArcsAndLeavesWhatItCannotSolve)
{
  // A major arc (a lens's outer film) keeps its bulge: one film of a straightened equilibrium
  // made a major arc, the rest estimated around it.
  {
    auto [relaxed, m] = StraightenedEquilibrium(Boundary::Free, 300, 2);
    Index film = None;
    for (Index e = 0; e < m.NumberOfFilms() && film == None; ++e)
    {
      film = m.IsGhost(m.Face(2 * e)) || m.IsGhost(m.Face(2 * e + 1)) ? e : None;
    }
    ASSERT_NE(film, None);
    m.bulges[film] = (m.IsGhost(m.Face(2 * film)) ? -1.0 : 1.0) * 1.8; // bulging out of the cluster
    const double before = m.bulges[film];
    const bool kept = EstimateStartPressures(m, Gamma);
    EXPECT_TRUE(kept);
    EXPECT_EQ(m.bulges[film], before);
    for (Index e = 0; e < m.NumberOfFilms(); ++e)
    {
      ASSERT_TRUE(std::abs(m.bulges[e]) < Pi) << e;
    }
  }
  // A double bubble: both cells two-sided, their outer films major arcs; nothing ties their
  // pressures to the ghost's, so there is no estimate, and the start relaxes as it was.
  {
    GeneratorOptions g;
    g.kind = NetworkKind::Double;
    Mesh m;
    std::string err;
    ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
    ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(50, 0.0)).converged);
    StraightenFilms(m);
    const Mesh before = m;
    EXPECT_FALSE(EstimateStartPressures(m, Gamma));
    EXPECT_EQ(m.bulges, before.bulges);
    EXPECT_EQ(m.cells[0].pressure, before.cells[0].pressure);
    EXPECT_TRUE(RelaxNewton(m, foamtest::Newton(50, 0.0)).converged);
  }
  // Tori of a few cells (cells that border themselves): whatever the estimate does, the state
  // stays solvable and relaxes.
  for (long long cells : { 3, 4, 5 })
  {
    Mesh m = Voronoi(Boundary::Periodic, cells, 1);
    ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(200, 0.05)).converged) << cells;
    StraightenFilms(m);
    EstimateStartPressures(m, Gamma);
    EXPECT_EQ(CheckSolvable(m, SolveOptions{}), "") << cells;
    EXPECT_TRUE(RelaxNewton(m, foamtest::Newton(50, 0.0)).converged) << cells;
  }
}

namespace
{
/** A relaxed network, checked independently of the solver's report: valid, the areas and angles
 *  within o's tolerances, every cell's turning identity and every film's Laplace-Young law
 *  below 1e-8. Returns the largest turning and Laplace-Young residuals. */
std::pair<double, double> ExpectIdentities(const Mesh& m, const NewtonOptions& o)
{
  EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  const EquilibriumReport measured = Measure(m, SolveOptions{});
  EXPECT_LT(measured.maxAreaError, o.areaTolerance);
  EXPECT_LT(measured.maxAngleError * Pi / 180.0, o.angleTolerance);
  double turning = 0.0, laplace = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      turning = std::max(turning, std::abs(TurningResidual(m, f, Gamma)) / (2.0 * Gamma));
    }
  }
  for (Index h = 0; h < 2 * m.NumberOfFilms(); h += 2)
  {
    laplace = std::max(laplace, std::abs(LaplaceResidual(m, h, Gamma)));
  }
  EXPECT_LT(turning, 1e-8);
  EXPECT_LT(laplace, 1e-8);
  return { turning, laplace };
}

/** Relaxes start with o, and with o's option switched the other way: both converge with T1
 *  flips, and count (the report's steps of that option) is positive only with the option on
 *  (noCase: why, if not). Then check(m, options, report) on each result. */
template <typename Check>
void RelaxWithAndWithout(const Mesh& start, const NewtonOptions& o, bool NewtonOptions::*option,
  int EquilibriumReport::*count, const char* noCase, Check&& check)
{
  NewtonOptions other = o;
  other.*option = !(o.*option);
  for (const NewtonOptions& options : { o, other })
  {
    SCOPED_TRACE(options.*option ? "the option on" : "the option off");
    Mesh m = start;
    const EquilibriumReport r = RelaxNewton(m, options);
    ASSERT_TRUE(r.converged) << r.ToString();
    if (options.*option)
    {
      EXPECT_GT(r.*count, 0) << noCase;
    }
    else
    {
      EXPECT_EQ(r.*count, 0);
    }
    EXPECT_GT(r.t1Flips, 0);
    check(m, options, r);
  }
}
} // namespace

TEST(SaddlePoint, AFewTanglingCellsGrowTheShiftAroundThemOnly)
{
  // Raw 1,000-cell Poisson-Voronoi starts (seed 1, T1 on). Some steps are cut short because a
  // few cells tangle at their full length: with NewtonOptions::regionalShift (the default) the
  // shift grows around those cells only, without it fourfold everywhere. Both paths reach an
  // equilibrium (other local minima: a raw start's path decides its flips): valid, the areas
  // met, every junction at 120 degrees, every cell's turning identity and every film's
  // Laplace-Young law to the tolerances. (Measured: raw 10^5-cell starts, free 282.5 -> 235.4 s
  // and periodic 281.2 -> 264.0 s, one run each, side by side.)
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh start = Voronoi(b, 1000, 1);
    const NewtonOptions o = foamtest::Newton(400, 0.05);
    ASSERT_TRUE(o.regionalShift);
    RelaxWithAndWithout(start, o, &NewtonOptions::regionalShift,
      &EquilibriumReport::regionalSteps, "no step was cut short by a few cells: another case",
      [&](Mesh& m, const NewtonOptions& options, const EquilibriumReport& r) {
        const auto [turning, laplace] = ExpectIdentities(m, o);
        std::cout << BoundaryName(b) << (options.regionalShift ? ", regional: " : ", global: ")
                  << r.ToString() << " (" << r.regionalSteps << " regional steps); turning "
                  << turning << " rad, Laplace " << laplace << "\n";
      });
  }
}

TEST(SaddlePoint, CellsThatLoopAtSmallShiftsAreLeftToALargerOne)
{
  // The first iteration of raw 3,000-cell Poisson-Voronoi tori (seeds 8, 22, 24, 30; T1 on):
  // every trial of its first three shifts (1e-10 to 8e-4) loops some cells, and fewer at a
  // quarter of the step than at the full one, the same ones at the last trial of the second and
  // the third. Below SameCellsShift that does not refuse the iteration (it did until the rule
  // had that bound): a larger shift untangles them, and the step is taken, valid, with a lower
  // residual. (At 10^5 cells the rule never fires on the raw starts; on a raw 10^6-cell torus
  // it refused at shifts of 336 and 2,680, where no small case here reaches it.)
  for (std::uint64_t seed : { 8, 22, 24, 30 })
  {
    SCOPED_TRACE(seed);
    Mesh m = Voronoi(Boundary::Periodic, 3000, seed);
    const NewtonOptions o = foamtest::Newton(400, 0.05);
    std::unique_ptr<LinearSolver> solver = MakeLinearSolver(MatrixKind::Indefinite);
    ASSERT_TRUE(solver);
    std::unique_ptr<NewtonSystem> system = MakeSaddlePointSystem(m, o, *solver);
    IterationResult built;
    ASSERT_TRUE(system->Rebuild(built)) << built.failure;
    const double before = system->Residual();
    const IterationResult step = system->Iterate();
    ASSERT_TRUE(step.accepted) << "refused at " << step.tangled.size() << " looping cells";
    EXPECT_TRUE(step.tangled.empty());
    EXPECT_GT(system->Factorizations, 3) << "no trial looped at the first three shifts: another case";
    EXPECT_LT(system->Residual(), before);
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      m.WrapJunction(v); // into the period, as the Newton loop does after each step
    }
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  }
}

TEST(SaddlePoint, StepsThatCurveUpwardsAreTakenAtAWrongInertia)
{
  // Raw 1,000-cell Poisson-Voronoi starts (seed 6, T1 on). Some of their factorizations have a
  // few more negative eigenvalues than a stable foam's; with NewtonOptions::inertiaFreeSteps
  // the step is still taken where it curves upwards along itself, without it (the default) the
  // shift grows. Both reach an equilibrium (other local minima: a raw start's path decides its
  // flips), and a minimum: the inertia-free steps are not taken near the end, so the last
  // steps' inertia test holds. Checked independently of the solver's report: areas, angles,
  // every cell's turning identity and every film's Laplace-Young law, and, after one more solve
  // to tight tolerances (a free cluster's rotation is a zero mode only there), a stable foam's
  // inertia.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    SCOPED_TRACE(BoundaryName(b));
    const Mesh start = Voronoi(b, 1000, 6);
    NewtonOptions o = foamtest::Newton(400, 0.05);
    EXPECT_FALSE(o.inertiaFreeSteps);
    o.inertiaFreeSteps = true;
    RelaxWithAndWithout(start, o, &NewtonOptions::inertiaFreeSteps,
      &EquilibriumReport::inertiaFreeSteps, "no factorization had a wrong inertia: another case",
      [&](Mesh& m, const NewtonOptions& options, const EquilibriumReport& r) {
        ExpectIdentities(m, o);
        NewtonOptions tight = Tight(NewtonMethod::SaddlePoint);
        tight.t1.distance = 0.05;
        const EquilibriumReport again = RelaxNewton(m, tight);
        ASSERT_TRUE(again.converged) << again.ToString();
        EXPECT_EQ(again.t1Flips, 0);
        EXPECT_NEAR(again.energy, r.energy, 1e-9 * r.energy);
        const SaddlePointInertia inertia = InertiaOf(m, Gamma);
        EXPECT_TRUE(inertia.Stable()) << inertia.negative << " negative eigenvalues for "
                                      << inertia.constraints << " constraints";
        std::cout << BoundaryName(b)
                  << (options.inertiaFreeSteps ? ", inertia-free: " : ", always: ") << r.ToString()
                  << " (" << r.inertiaFreeSteps << " inertia-free steps)\n";
      });
  }
}

TEST(SaddlePoint, AStepAtAWrongInertiaDoesNotEndAtASaddle)
{
  // The 12-sided flower's equilibrium is a saddle (InertiaTellsAStableFoamFromASaddle). From
  // its junctions moved by 1e-3 at random (seeds 1-8), one step at its wrong inertia (9
  // negative eigenvalues too many) lands back near the saddle, and chord steps from that
  // factorization would end there. Two rules keep NewtonOptions::inertiaFreeSteps from it: such
  // a step, which cuts the residual more than tenfold, is made again with the inertia right,
  // and no chord step follows a step at a wrong inertia. Every start ends at the lower minimum,
  // as without the option. (Without both rules, starts end at the saddle and this test fails;
  // either rule alone passes it. Measured with the rules, 8, 10, 12 and 14 sides, moves of 1e-5
  // to 3e-2 and seeds 1-8: no start ended at the saddle, with the option or without; at
  // default tolerances 6 of 80 either way keep a few near-zero modes below the smallest shift,
  // at the minimum's energy.)
  std::string err;
  Mesh twelve;
  ASSERT_TRUE(MakeFlower(12, 1.0, twelve, &err)) << err;
  const EquilibriumReport saddle = RelaxNewton(twelve, Tight(NewtonMethod::LevenbergMarquardt));
  ASSERT_TRUE(saddle.converged) << saddle.ToString();
  ASSERT_FALSE(InertiaOf(twelve, Gamma).Stable());
  int inertiaFree = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
  {
    SCOPED_TRACE(seed);
    Mesh m = twelve;
    MoveJunctionsAtRandom(m, 1e-3, seed);
    NewtonOptions o = foamtest::Newton(300, 0.05);
    o.fallback = false;
    o.inertiaFreeSteps = true;
    const EquilibriumReport r = RelaxNewton(m, o);
    ASSERT_TRUE(r.converged) << r.ToString();
    inertiaFree += r.inertiaFreeSteps;
    EXPECT_LT(r.energy, saddle.energy * (1.0 - 1e-6));
    NewtonOptions tight = Tight(NewtonMethod::SaddlePoint);
    tight.t1.distance = 0.05;
    ASSERT_TRUE(RelaxNewton(m, tight).converged);
    EXPECT_TRUE(InertiaOf(m, Gamma).Stable());
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  }
  std::cout << inertiaFree << " steps at a wrong inertia in 8 starts\n";
}
