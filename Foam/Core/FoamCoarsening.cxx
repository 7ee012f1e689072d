#include "FoamCoarsening.h"

#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamText.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace foam
{

std::string CheckCoarseningOptions(const CoarseningOptions& o)
{
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(o.newton.gamma))
  {
    return "gamma must be positive and finite";
  }
  const std::string gas = o.gas.Check();
  if (!gas.empty())
  {
    return gas;
  }
  if (!positive(o.dt))
  {
    return "dt must be positive and finite";
  }
  if (!positive(o.newton.t1.distance))
  {
    return "T_dist must be positive and finite";
  }
  if (!positive(o.t2Area))
  {
    return "T_area must be positive and finite";
  }
  if (o.maxStepParts < 1 || o.maxStepParts > 64 || (o.maxStepParts & (o.maxStepParts - 1)) != 0)
  {
    return "the largest number of parts of a step must be a power of 2 from 1 to 64";
  }
  if (o.newton.maxIterations < 1)
  {
    return "the iteration limit must be at least 1";
  }
  if (!positive(o.newton.areaTolerance) || !positive(o.newton.angleTolerance))
  {
    return "the tolerances must be positive";
  }
  return std::string();
}

std::string BlockedByTopology(const Mesh& m, double t1Distance)
{
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    const double length = Norm(c);
    if (length < t1Distance && CheckT1(m, e) == T1Refusal::SameCellAtBothEnds)
    {
      const Index end = m.Face(m.NextAround(m.NextAround(2 * e)));
      const std::string cell = m.IsGhost(end) ? std::string("the atmosphere")
                                              : Cat("cell ", m.cells[end].id);
      return Cat("the film between cells ", m.cells[m.Face(2 * e)].id, " and ",
        m.cells[m.Face(2 * e + 1)].id, " shrank to ", length, "; its T1 would put ", cell,
        " on both sides of the new film", m.IsPeriodic() ? " (it would wrap around the torus)" : "",
        ", which this model does not hold");
    }
  }
  return {};
}

bool CoarseningEnded(const Mesh& m, std::string* why)
{
  const Index n = m.NumberOfCells();
  if (m.IsPeriodic() && n > 3)
  {
    // Only hexagons: von Neumann's law (and, at equilibrium, the diffusion flux) is zero for
    // every cell, so nothing changes any more.
    bool hexagons = true;
    for (Index f = 0; f < m.NumberOfFaces() && hexagons; ++f)
    {
      hexagons = m.Sides(f) == 6;
    }
    if (hexagons)
    {
      if (why)
      {
        *why = Cat("all ", n, " cells are hexagons: the foam is stationary, nothing coarsens any more");
      }
      return true;
    }
  }
  const bool ended = m.IsPeriodic() ? n <= 3 : n <= 2;
  if (ended && why)
  {
    *why = m.IsPeriodic() ? Cat(n, " cells are left: a torus holds no fewer")
                          : (n == 2 ? std::string("two cells are left: a double bubble")
                                    : Cat(n, " cell is left"));
  }
  return ended;
}

EquilibriumReport PrepareStart(Mesh& m, const CoarseningOptions& o)
{
  m.CanonicalizeStoredHalfEdges();
  EquilibriumReport r = Measure(m, o.newton);
  r.failure = CheckSolvable(m, o.newton);
  if (!r.failure.empty())
  {
    r.converged = false;
    return r;
  }
  if (!r.converged)
  {
    NewtonOptions start = o.newton;
    start.maxIterations = 4 * o.newton.maxIterations;
    r = RelaxNewton(m, start);
    m.CanonicalizeStoredHalfEdges();
  }
  return r;
}

namespace
{
StepReport OneStep(Mesh& m, const CoarseningOptions& o)
{
  const auto t0 = std::chrono::steady_clock::now();
  StepReport r;
  const double floor = 0.1 * o.t2Area;
  // 1. Gas exchange (all changes from the same state).
  std::vector<double> change;
  o.gas.TargetChanges(m, o.newton.gamma, o.dt, change);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    m.cells[f].targetArea += change[f];
  }
  // 2. Events: the chosen cells, then the small ones, smallest target first.
  for (std::int64_t id : o.collapse)
  {
    if (CoarseningEnded(m))
    {
      break;
    }
    const CollapseResult c = CollapseCell(m, id, o.newton.t1.newLength * o.newton.t1.distance);
    r.collapseFlips += c.t1Flips;
    (c.result == RemovalRefusal::Done ? r.collapses : r.refused)++;
  }
  // Small cells, smallest target first, by BubbleId (removals renumber the cells); again while
  // removals leave new ones (a removed cell's neighbours lose a side: a small four-sided one
  // becomes three-sided), a cell refused once not tried again.
  std::vector<std::int64_t> refused;
  for (bool removed = true; removed && !CoarseningEnded(m);)
  {
    removed = false;
    for (const auto& [area, id] : SmallCells(m, o.t2Area, floor))
    {
      (void)area;
      if (std::find(refused.begin(), refused.end(), id) != refused.end())
      {
        continue;
      }
      if (CoarseningEnded(m))
      {
        break;
      }
      const Index f = FindCell(m, id);
      if (f == None)
      {
        continue;
      }
      const int n = m.Sides(f);
      if (n > 3 && m.cells[f].targetArea > floor)
      {
        continue; // a neighbour's removal changed it
      }
      const CollapseResult c = CollapseCell(m, id, o.newton.t1.newLength * o.newton.t1.distance);
      r.collapseFlips += c.t1Flips;
      if (c.result == RemovalRefusal::Done)
      {
        (n == 2 ? r.lenses : (n == 3 ? r.t2 : r.collapses))++;
        removed = true;
      }
      else
      {
        ++r.refused;
        refused.push_back(id);
      }
    }
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f) && m.cells[f].targetArea < floor)
    {
      m.cells[f].targetArea = floor; // a refused or shrinking cell keeps a valid target
    }
  }
  // Keep the sum exactly Lx*Ly on a torus (rounding, and the floor above).
  BalancePeriodicTargets(m);
  // 3. Equilibrium; the cells that its flips leave with two or three sides and a target of at
  // most T_area vanish in it (T1Options::t2Area).
  NewtonOptions newton = o.newton;
  newton.t1.t2Area = o.t2Area;
  r.equilibrium = RelaxNewton(m, newton);
  r.t2 += r.equilibrium.t2Removals;
  r.lenses += r.equilibrium.lensRemovals;
  if (!r.equilibrium.converged && !r.equilibrium.stoppedByLimit)
  {
    // Only a film that has collapsed (far below T_dist; such a film cannot stay in an
    // equilibrium) explains the failure; the time and memory limits are failures of their own.
    r.blocked = BlockedByTopology(m, 1e-6 * o.newton.t1.distance);
  }
  m.CanonicalizeStoredHalfEdges(); // the state a file of it gives back exactly
  const ValidationReport v = Validate(m);
  if (!v.Ok())
  {
    r.invalid = v.Summary();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/** The step failed in a way a shorter step may not: no equilibrium (not at a time or memory
 *  limit, not blocked by the topology), or an invalid network. */
bool Retryable(const StepReport& r)
{
  if (!r.equilibrium.converged)
  {
    return !r.equilibrium.stoppedByLimit && r.blocked.empty();
  }
  return !r.invalid.empty();
}

/** Adds the events and the solver's work of `part` to `into`; the equilibrium's measures are
 *  `part`'s (the last part's). */
void AddPart(StepReport& into, const StepReport& part)
{
  into.t2 += part.t2;
  into.lenses += part.lenses;
  into.collapses += part.collapses;
  into.collapseFlips += part.collapseFlips;
  into.refused += part.refused;
  EquilibriumReport e = part.equilibrium;
  const EquilibriumReport& s = into.equilibrium;
  e.AddWork(s);
  e.AddFlips(s);
  e.fallback = e.fallback || s.fallback;
  e.stages = std::max(e.stages, s.stages);
  into.equilibrium = e;
  into.blocked = part.blocked;
  into.invalid = part.invalid;
}

/** The whole step, or its parts of dt (parts > 1) one after the other, from `start`, reported
 *  in `r`; true when every part converged to a valid network. `m` becomes the result when it
 *  is true or parts is 1. */
bool StepInParts(const Mesh& start, Mesh& m, const CoarseningOptions& o, int parts, StepReport& r)
{
  Mesh trial = start;
  CoarseningOptions part = o;
  part.dt = o.dt / parts;
  StepReport sum;
  bool ok = true;
  for (int k = 0; k < parts && ok && !CoarseningEnded(trial); ++k)
  {
    const StepReport p = OneStep(trial, part);
    part.collapse.clear();
    AddPart(sum, p);
    ok = p.equilibrium.converged && !Retryable(p);
  }
  sum.parts = parts;
  r = sum;
  if (ok || parts == 1)
  {
    m = std::move(trial);
  }
  return ok;
}
} // namespace

StepReport CoarseningStep(Mesh& m, const CoarseningOptions& o, const Mesh* start)
{
  const auto t0 = std::chrono::steady_clock::now();
  Mesh own;
  if (start == nullptr)
  {
    own = m;
    start = &own;
  }
  // A step too long for the foam (e.g. small cells that lose most of their area at once, so
  // that no equilibrium is found from the start the step gives) is repeated from its start in
  // 2, then 4 parts of dt, each part a step of its own (the chosen cells collapse in the first);
  // the result is the same as those shorter steps run one by one. The whole step is tried first
  // without the saddle point's fallbacks, the parts with its target stages but without
  // Levenberg-Marquardt (minutes on 10^4 cells where 2 parts took 41 iterations); the whole
  // step with both comes last.
  const bool fallbackLast = o.newton.method == NewtonMethod::SaddlePoint && o.newton.fallback;
  CoarseningOptions first = o, part = o;
  first.newton.fallback = false;
  part.newton.levenbergMarquardtFallback = false;
  StepReport r = OneStep(m, first);
  EquilibriumReport dropped; // the work of the attempts not kept
  auto attempt = [&](const CoarseningOptions& options, int parts)
  {
    StepReport tried;
    if (StepInParts(*start, m, options, parts, tried) || parts == 1)
    {
      dropped.AddWork(r.equilibrium);
      r = tried;
    }
    else
    {
      dropped.AddWork(tried.equilibrium);
    }
  };
  for (int parts = 2; parts <= o.maxStepParts && Retryable(r); parts *= 2)
  {
    attempt(part, parts);
  }
  if (fallbackLast && Retryable(r))
  {
    attempt(o, 1);
  }
  r.equilibrium.AddWork(dropped);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

} // namespace foam
