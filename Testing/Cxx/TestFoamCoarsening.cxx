// Coarsening: hundreds of steps with both gas models, every step converged and every invariant
// true; with diffusion, von Neumann's law for the cells whose side number did not change.
#include "FoamCoarsening.h"
#include "FoamCoarseningRun.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

using namespace foam;
using foamtest::Problems;

namespace
{
Mesh RelaxedFoam(Boundary b, long long cells, std::uint64_t seed)
{
  GeneratorOptions g;
  g.boundary = b;
  g.cells = cells;
  g.seed = seed;
  g.lloyd = 2;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(g, m, &err)) << err;
  const EquilibriumReport r = RelaxNewton(m, foamtest::Newton(100, 0.05));
  EXPECT_TRUE(r.converged) << r.ToString();
  return m;
}

struct CellState
{
  int sides;
  double area;
};

std::map<std::int64_t, CellState> States(const Mesh& m)
{
  std::map<std::int64_t, CellState> s;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      s[m.cells[f].id] = { m.Sides(f), CellArea(m, f) };
    }
  }
  return s;
}
} // namespace

TEST(FoamCoarsening, OptionsAreChecked)
{
  CoarseningOptions o;
  EXPECT_EQ(CheckCoarseningOptions(o), "");
  o.newton.gamma = -1.0;
  EXPECT_NE(CheckCoarseningOptions(o), "");
  o = CoarseningOptions();
  o.newton.t1.distance = 0.0;
  EXPECT_NE(CheckCoarseningOptions(o).find("T_dist"), std::string::npos);
  o = CoarseningOptions();
  o.t2Area = std::nan("");
  EXPECT_NE(CheckCoarseningOptions(o).find("T_area"), std::string::npos);
  o = CoarseningOptions();
  o.dt = 0.0;
  EXPECT_NE(CheckCoarseningOptions(o).find("dt"), std::string::npos);
  GasModel g;
  EXPECT_TRUE(ParseGasModel("diffusion", g));
  EXPECT_EQ(g, GasModel::Diffusion);
  EXPECT_FALSE(ParseGasModel("osmosis", g));
}

TEST(FoamCoarsening, DiffusionIsVonNeumannAtEquilibrium)
{
  // The turning identity: at an exact equilibrium the diffusion flux is von Neumann's rate.
  const Mesh m = RelaxedFoam(Boundary::Free, 120, 4);
  CoarseningOptions imposed, diffusion;
  diffusion.gas.model = GasModel::Diffusion;
  const double law = imposed.gas.VonNeumannSlope(imposed.newton.gamma) * imposed.dt;
  EXPECT_DOUBLE_EQ(law, (2.0 * Pi / 3.0) * imposed.newton.gamma * imposed.gas.kappa * imposed.dt);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      EXPECT_NEAR((diffusion.gas.TargetChange(m, f, diffusion.newton.gamma, diffusion.dt) -
                    imposed.gas.TargetChange(m, f, imposed.newton.gamma, imposed.dt)) / law,
        0.0, 1e-6)
        << "cell " << f << " with " << m.Sides(f) << " sides";
    }
  }
}

class CoarseningRuns : public ::testing::TestWithParam<std::tuple<GasModel, Boundary>>
{
};

TEST_P(CoarseningRuns, HundredsOfConvergedSteps)
{
  const auto [gas, boundary] = GetParam();
  Mesh m = RelaxedFoam(boundary, 300, 7);
  CoarseningOptions o;
  o.gas.model = gas;
  o.gas.kappa = 40.0; // gamma kappa = 0.01: about a third of the cells go in 200 steps
  int t1 = 0, t2 = 0, steps = 0;
  long long checked = 0;
  double worstLaw = 0.0;
  const double law = (2.0 * Pi / 3.0) * o.newton.gamma * o.gas.kappa;
  // (A sanitizer tree: 50 steps.)
  const int wanted = static_cast<int>(foamtest::Scaled(200, 50));
  for (; steps < wanted && !CoarseningEnded(m); ++steps)
  {
    const auto before = States(m);
    const StepReport r = CoarseningStep(m, o);
    ASSERT_TRUE(r.equilibrium.converged) << "step " << steps << ": " << r.equilibrium.ToString();
    ASSERT_EQ(r.refused, 0) << "step " << steps;
    t1 += r.T1();
    t2 += r.T2();
    const ValidationReport v = Validate(m);
    ASSERT_TRUE(v.Ok()) << "step " << steps << ": " << Problems(v);
    const foamtest::SideStats s = foamtest::Sides(m);
    if (m.IsPeriodic())
    {
      ASSERT_EQ(s.sumN, 6 * s.cells);
    }
    else
    {
      ASSERT_EQ(m.NumberOfJunctions(), 2 * (m.NumberOfCells() - 1));
    }
    if (gas == GasModel::Diffusion && r.T2() == 0)
    {
      // dA/dt of cells whose side number did not change against von Neumann's law.
      for (const auto& [id, after] : States(m))
      {
        const auto it = before.find(id);
        if (it == before.end() || it->second.sides != after.sides)
        {
          continue;
        }
        const double rate = (after.area - it->second.area) / o.dt;
        worstLaw = std::max(worstLaw, std::abs(rate - law * (after.sides - 6)) / law);
        ++checked;
      }
    }
  }
  std::cout << GasModelName(gas) << ", " << BoundaryName(boundary) << ": " << steps << " steps, "
            << m.NumberOfCells() << " cells left, " << t1 << " T1, " << t2 << " T2";
  if (gas == GasModel::Diffusion)
  {
    std::cout << "; von Neumann checked on " << checked << " cell steps, worst |rate - law| / "
              << "(2 pi gamma kappa / 3) = " << worstLaw;
    EXPECT_GT(checked, 25 * wanted);
    EXPECT_LT(worstLaw, 1e-5);
  }
  std::cout << "\n";
  EXPECT_EQ(steps, wanted);
  EXPECT_LT(m.NumberOfCells(), 250);
  EXPECT_GT(t2, 30);
}

INSTANTIATE_TEST_SUITE_P(Models, CoarseningRuns,
  ::testing::Combine(::testing::Values(GasModel::Imposed, GasModel::Diffusion),
    ::testing::Values(Boundary::Free, Boundary::Periodic)),
  [](const ::testing::TestParamInfo<std::tuple<GasModel, Boundary>>& p) {
    return std::string(GasModelName(std::get<0>(p.param))) + "_" +
      BoundaryName(std::get<1>(p.param));
  });

TEST(FoamCoarsening, ARunEndsWithADoubleBubble)
{
  Mesh m = RelaxedFoam(Boundary::Free, 12, 3);
  CoarseningOptions o;
  o.gas.kappa = 100.0;
  int steps = 0;
  std::string why;
  for (; steps < 2000 && !CoarseningEnded(m, &why); ++steps)
  {
    const StepReport r = CoarseningStep(m, o);
    ASSERT_TRUE(r.equilibrium.converged) << "step " << steps << ": " << r.equilibrium.ToString();
    ASSERT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
  }
  EXPECT_EQ(m.NumberOfCells(), 2);
  EXPECT_NE(why.find("double bubble"), std::string::npos);
  // The last two cells are an equilibrium double bubble (their films are arcs of equal radius
  // when their areas are equal; here only the turning identity is checked).
  for (Index f = 0; f < 2; ++f)
  {
    EXPECT_EQ(m.Sides(f), 2);
    EXPECT_NEAR(TurningResidual(m, f, o.newton.gamma) / o.newton.gamma, 0.0, 1e-5);
  }
}

TEST(FoamCoarsening, APeriodicFoamOfHexagonsHasEnded)
{
  // A run from 300 cells once reached four hexagons on the torus and would have gone on forever.
  Mesh m;
  std::string err, why;
  ASSERT_TRUE(MakePeriodicHoneycomb(2, 2, m, &err)) << err;
  EXPECT_TRUE(CoarseningEnded(m, &why));
  EXPECT_NE(why.find("hexagons"), std::string::npos) << why;
  ASSERT_EQ(T1Flip(m, 0, 0.3), T1Refusal::Done); // two pentagons, two heptagons: it coarsens
  EXPECT_FALSE(CoarseningEnded(m));
}

TEST(FoamCoarsening, GasModelsAndTheirVonNeumannSlope)
{
  GasExchange gas;
  EXPECT_EQ(gas.Check(), "");
  EXPECT_DOUBLE_EQ(gas.VonNeumannSlope(0.00025), (2.0 * Pi / 3.0) * 0.00025 * 100.0);
  gas.model = GasModel::NoExchange;
  EXPECT_EQ(gas.VonNeumannSlope(0.00025), 0.0);
  gas.kappa = -1.0;
  EXPECT_NE(gas.Check().find("kappa"), std::string::npos);
  // Imposed: exactly eq. 14 for every cell; none: nothing.
  const Mesh m = RelaxedFoam(Boundary::Periodic, 60, 2);
  GasExchange imposed;
  std::vector<double> change;
  imposed.TargetChanges(m, 0.00025, 2.0, change);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    EXPECT_DOUBLE_EQ(change[f], (2.0 * Pi / 3.0) * 0.00025 * 100.0 * (m.Sides(f) - 6) * 2.0);
  }
  gas.model = GasModel::NoExchange;
  gas.kappa = 1.0;
  gas.TargetChanges(m, 0.00025, 2.0, change);
  for (double x : change)
  {
    EXPECT_EQ(x, 0.0);
  }
}

TEST(FoamCoarsening, AStepTooLongIsMadeInParts)
{
  // Gas diffusion on a 100-cell torus with dt 660: the small cells lose most of their area in
  // one step (95 cells go) and the whole step reaches no equilibrium; it is made in parts of dt
  // instead, and the result is exactly that of the shorter steps run one by one. (dt 30 was
  // enough to fail until cells that loop at every trial were repaired at once, dt 40 until small
  // cells that the solve's flips leave three-sided vanished in it, dt 60 until stiff steps
  // changed the pressures by the gradient alone, dt 240 until flips came once the network had
  // settled, dt 600 until the shift grew only around the cells that cut a step short; dt 90-330,
  // 600, 630 and 690 now pass whole, dt 360-480 only in parts, but without them their target
  // stages fail too, where this one's (and dt 540's) do not.)
  Mesh start = RelaxedFoam(Boundary::Periodic, 100, 1);
  CoarseningOptions o;
  o.gas.model = GasModel::Diffusion;
  o.dt = 660.0;
  Mesh whole = start;
  const StepReport r = CoarseningStep(whole, o);
  ASSERT_TRUE(r.equilibrium.converged) << r.equilibrium.ToString();
  ASSERT_GT(r.parts, 1) << "the whole step no longer fails: the case needs a longer dt";
  EXPECT_TRUE(Validate(whole).Ok()) << Problems(Validate(whole));
  // The parts come before the saddle point's fallbacks, which none of them needed; without
  // parts (maxStepParts 1) the whole step is made with the fallbacks, and its target stages
  // (the geometric path; with the straight one it ended in Levenberg-Marquardt, failing) reach
  // an equilibrium without Levenberg-Marquardt.
  EXPECT_FALSE(r.equilibrium.fallback) << r.equilibrium.ToString();
  EXPECT_EQ(r.equilibrium.stages, 0) << r.equilibrium.ToString();
  {
    CoarseningOptions one = o;
    one.maxStepParts = 1;
    Mesh m = start;
    const StepReport w = CoarseningStep(m, one);
    EXPECT_EQ(w.parts, 1);
    ASSERT_TRUE(w.equilibrium.converged) << w.equilibrium.ToString();
    EXPECT_GE(w.equilibrium.stages, 4) << w.equilibrium.ToString();
    EXPECT_FALSE(w.equilibrium.fallback) << w.equilibrium.ToString();
    EXPECT_TRUE(Validate(m).Ok()) << Problems(Validate(m));
    one.maxStepParts = 3;
    EXPECT_FALSE(CheckCoarseningOptions(one).empty());
  }
  CoarseningOptions part = o;
  part.dt = o.dt / r.parts;
  Mesh parts = start;
  StepReport sum;
  for (int k = 0; k < r.parts; ++k)
  {
    const StepReport p = CoarseningStep(parts, part);
    ASSERT_TRUE(p.equilibrium.converged) << "part " << k << ": " << p.equilibrium.ToString();
    EXPECT_EQ(p.parts, 1) << "part " << k;
    sum.t2 += p.T2();
    sum.collapseFlips += p.T1();
    sum.equilibrium.AddWork(p.equilibrium);
  }
  std::string differ;
  EXPECT_TRUE(SameNetwork(whole, parts, &differ)) << differ;
  EXPECT_EQ(r.T2(), sum.t2);
  EXPECT_EQ(r.T1(), sum.collapseFlips);
  // The report's work is the parts' and that of the whole step's failed attempt.
  EXPECT_GT(r.equilibrium.sweeps, sum.equilibrium.sweeps);
  EXPECT_GT(r.equilibrium.factorizations, sum.equilibrium.factorizations);
  std::cout << "dt " << o.dt << " in " << r.parts << " parts: " << r.T1() << " T1, " << r.T2()
            << " T2, " << r.equilibrium.ToString() << "\n";
}

TEST(FoamCoarsening, ARunStepsEndsAndRepeatsFromAnyOfItsStates)
{
  // The run object: it starts, steps and ends (a double bubble, with why); a run started from a
  // state it passed through, with that state's step, time and totals, repeats it exactly.
  const Mesh start = RelaxedFoam(Boundary::Free, 40, 5);
  CoarseningOptions o;
  o.gas.kappa = 100.0;
  CoarseningRun whole(o);
  std::string why;
  ASSERT_TRUE(whole.Start(start, 0, 0.0, {}, &why)) << why;
  EXPECT_FALSE(whole.Ended());
  Mesh middle;
  int middleStep = -1;
  double middleTime = 0.0;
  CoarseningRun::Totals middleTotals;
  CoarseningRun::Status status = CoarseningRun::Status::Stepped;
  // The vanished cells by their side number before the step, counted here from the states.
  std::map<int, long long> vanished;
  while (!whole.Ended())
  {
    const Mesh before = whole.State();
    status = whole.Advance();
    ASSERT_NE(status, CoarseningRun::Status::Failed) << whole.Why();
    ASSERT_TRUE(Validate(whole.State()).Ok());
    for (Index f = 0; f < before.NumberOfFaces(); ++f)
    {
      if (!before.IsGhost(f) && FindCell(whole.State(), before.cells[f].id) == None)
      {
        ++vanished[before.Sides(f)];
      }
    }
    if (whole.Step() == 12)
    {
      middle = whole.State();
      middleStep = whole.Step();
      middleTime = whole.Time();
      middleTotals = whole.RunTotals();
    }
    ASSERT_LT(whole.Step(), 5000);
  }
  EXPECT_EQ(status, CoarseningRun::Status::Stepped); // the step that left a double bubble
  EXPECT_EQ(whole.State().NumberOfCells(), 2);
  EXPECT_NE(whole.Why().find("double bubble"), std::string::npos) << whole.Why();
  EXPECT_EQ(whole.Advance(), CoarseningRun::Status::Ended); // nothing more to do
  EXPECT_EQ(whole.TotalT2(), 38);
  EXPECT_DOUBLE_EQ(whole.Time(), whole.Step() * o.dt);
  ASSERT_EQ(middleStep, 12);
  // The run's own count of the vanished cells: all 38, each by its sides before its step.
  const std::vector<long long>& bySides = whole.RunTotals().vanishedBySides;
  long long all = 0;
  for (std::size_t n = 0; n < bySides.size(); ++n)
  {
    all += bySides[n];
    EXPECT_EQ(bySides[n], vanished.count(int(n)) ? vanished.at(int(n)) : 0) << n << " sides";
  }
  EXPECT_EQ(all, 38);
  EXPECT_GT(vanished.size(), 1u) << "cells vanish from more than one side number";

  CoarseningRun again(o);
  ASSERT_TRUE(again.Start(middle, middleStep, middleTime, middleTotals, &why)) << why;
  while (!again.Ended())
  {
    ASSERT_NE(again.Advance(), CoarseningRun::Status::Failed) << again.Why();
  }
  std::string differ;
  EXPECT_TRUE(SameNetwork(again.State(), whole.State(), &differ)) << differ;
  EXPECT_EQ(again.Step(), whole.Step());
  EXPECT_EQ(again.TotalT1(), whole.TotalT1());
  EXPECT_EQ(again.TotalT2(), whole.TotalT2());
  EXPECT_EQ(again.RunTotals().vanishedBySides, whole.RunTotals().vanishedBySides);

  // Impossible options and starts are refused with a reason.
  CoarseningOptions bad = o;
  bad.dt = -1.0;
  CoarseningRun refused(bad);
  EXPECT_FALSE(refused.Start(start, 0, 0.0, {}, &why));
  EXPECT_NE(why.find("dt"), std::string::npos) << why;
}


TEST(FoamCoarsening, CellsThatTheSolvesFlipsLeaveSmallVanishInTheStep)
{
  // A 500-cell Poisson-Voronoi torus with gas diffusion (the CLI's start, seed 1): in many steps
  // the solve's flips leave a small cell with three (or two) sides; it vanishes in that solve
  // (T1Options::t2Area) instead of staying, far below its equilibrium size, until the next step.
  // After every step no such cell is left; the cells that went are the step's T2 count, and the
  // targets still fill the torus.
  GeneratorOptions g;
  g.boundary = Boundary::Periodic;
  g.cells = 500;
  g.seed = 1;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  CoarseningOptions o;
  o.gas.model = GasModel::Diffusion;
  ASSERT_TRUE(PrepareStart(m, o).converged);
  const double box = m.lx * m.ly;
  int inSolve = 0, steps = 0;
  const int wanted = static_cast<int>(foamtest::Scaled(40, 20));
  for (; steps < wanted; ++steps)
  {
    const Index cells = m.NumberOfCells();
    const StepReport r = CoarseningStep(m, o);
    ASSERT_TRUE(r.equilibrium.converged) << "step " << steps << ": " << r.equilibrium.ToString();
    EXPECT_EQ(cells - m.NumberOfCells(), r.T2()) << "step " << steps;
    inSolve += r.equilibrium.t2Removals + r.equilibrium.lensRemovals;
    double total = 0.0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      total += m.cells[f].targetArea;
      EXPECT_FALSE(m.Sides(f) <= 3 && m.cells[f].targetArea <= o.t2Area)
        << "step " << steps << ": cell " << m.cells[f].id << " has " << m.Sides(f)
        << " sides and target " << m.cells[f].targetArea;
    }
    EXPECT_NEAR(total, box, 1e-9 * box) << "step " << steps;
    ASSERT_TRUE(Validate(m).Ok()) << "step " << steps << ": " << Problems(Validate(m));
  }
  std::cout << steps << " steps: " << 500 - m.NumberOfCells() << " cells gone, " << inSolve
            << " of them in the solves\n";
  EXPECT_GT(inSolve, 3);
}
