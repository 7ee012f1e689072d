#include "FoamNewton.h"

#include "FoamEquations.h"
#include "FoamGeometry.h"
#include "FoamNewtonSystem.h"
#include "FoamText.h"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace foam
{

const char* NewtonMethodName(NewtonMethod m)
{
  return m == NewtonMethod::SaddlePoint ? "saddle-point" : "levenberg-marquardt";
}

bool ParseNewtonMethod(const std::string& text, NewtonMethod& out)
{
  if (text == "saddle-point")
  {
    out = NewtonMethod::SaddlePoint;
    return true;
  }
  if (text == "levenberg-marquardt")
  {
    out = NewtonMethod::LevenbergMarquardt;
    return true;
  }
  return false;
}

NewtonOptions NewtonOptions::For(NewtonMethod method)
{
  NewtonOptions o;
  o.method = method;
  o.t1.schedule =
    method == NewtonMethod::SaddlePoint ? T1Schedule::Batch : T1Schedule::EachIteration;
  return o;
}

void StateCopy::Save(const Mesh& m, bool withOffsets)
{
  this->positions.resize(m.junctions.size());
  for (std::size_t v = 0; v < m.junctions.size(); ++v)
  {
    this->positions[v] = m.junctions[v].pos;
  }
  this->bulges = m.bulges;
  this->pressures.resize(m.cells.size());
  for (std::size_t f = 0; f < m.cells.size(); ++f)
  {
    this->pressures[f] = m.cells[f].pressure;
  }
  this->offsets.clear();
  if (withOffsets && m.IsPeriodic())
  {
    this->offsets.resize(m.halfEdges.size());
    for (std::size_t h = 0; h < m.halfEdges.size(); ++h)
    {
      this->offsets[h] = { m.halfEdges[h].ox, m.halfEdges[h].oy };
    }
  }
}

void StateCopy::Restore(Mesh& m) const
{
  for (std::size_t v = 0; v < m.junctions.size(); ++v)
  {
    m.junctions[v].pos = this->positions[v];
  }
  m.bulges = this->bulges;
  for (std::size_t f = 0; f < m.cells.size(); ++f)
  {
    m.cells[f].pressure = this->pressures[f];
  }
  for (std::size_t h = 0; h < this->offsets.size(); ++h)
  {
    m.halfEdges[h].ox = this->offsets[h][0];
    m.halfEdges[h].oy = this->offsets[h][1];
  }
}

void SimpleCells(const Mesh& m, std::vector<char>& simple)
{
  simple.assign(m.NumberOfFaces(), 0);
#pragma omp parallel for schedule(static)
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    simple[f] = !m.IsGhost(f) && std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi;
  }
}

bool StepBreaksCells(const Mesh& m, const std::vector<char>& simple)
{
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    if (!(std::abs(m.bulges[e]) < Pi))
    {
      return true;
    }
  }
  // A step may not make a simple cell's boundary loop (winding other than once): such states can
  // meet every equation and still be no foam.
  int loops = 0;
#pragma omp parallel for schedule(static) reduction(+ : loops)
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    loops += simple[f] && !(std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi);
  }
  return loops > 0;
}

namespace
{
/** Systems smaller than this (about 2,000 cells) are assembled on one thread: below it, waking
 *  threads costs more than they gain. */
constexpr int ParallelUnknowns = 20000;
/** A converged network's due films flip at most this many at a time, each chunk with a patch
 *  relaxation (FoamT1Policy.h) of at most PatchIterations iterations (one patch around a larger
 *  batch covers the network: a 49-film patch of 28,000 unknowns did not converge in 20).
 *  Measured (one core, load 1): five 10,000-cell periodic diffusion steps (7,531 -> 6,487 cells,
 *  about 300 T1 and 200 T2 each) took 260 iterations and 68 s with one batch of all due films
 *  and patches of 4 rings after 12 iterations; 169 and 39-52 s in chunks; 143 and 27 s in chunks
 *  with patches of 2 rings after 25 iterations (the patches of 16 scattered flips have 10,000
 *  unknowns at 4 rings and often did not converge in 12). The Figure-6 run to the double bubble:
 *  351 s against 366 s, the same in one run of each; warm 10,000-cell frames: 4 factorizations
 *  either way. */
constexpr int PatchFlips = 16;
constexpr int PatchIterations = 25;
/** Residual patches (NewtonOptions::residualPatches): made when at most ResidualPatchEquations of
 *  the equations carry ResidualPatchShare of the residual's square, kept when they cut it by
 *  ResidualPatchGain at least. Measured with the repairs after refused patches (one core each,
 *  the previous binary beside, load about 2; whole-system factorizations): 10 periodic diffusion
 *  steps of 10^4 cells 177 -> 112, 30 Figure-6 steps 613 -> 401, the raw periodic 10^4 start
 *  84 -> 60, the raw free ones 54 -> 54 and 67 -> 59; the first three 10^5 coarsening steps
 *  11 / 28 / 14 -> 3 / 15 / 14. Chosen on the first: before the repairs 131, and 182 with 0.9
 *  of the square within 2 % of the equations; with them, a gain of 0.25 gave 164, and 0.9 or
 *  0.99 of the square, 0.5 % or 2 % of the equations or a gain of 0.9 109-117, within the spread
 *  of paths. */
constexpr double ResidualPatchShare = 0.95;
constexpr double ResidualPatchEquations = 0.01;
constexpr double ResidualPatchGain = 0.5;
/** The rings of cells around a residual patch's own (whatever T1Options::patchRings is). */
constexpr int ResidualPatchRings = 2;

/** A failed saddle-point solve whose start has a cell more than this fraction off its target is
 *  repeated in TargetStages stages of the targets (RelaxNewton) before Levenberg-Marquardt is
 *  tried (measured: a 2,000-cell periodic start with polydispersity 0.5, seed 8, that the saddle
 *  point and Levenberg-Marquardt both failed, converged in 4 stages and 127 iterations). */
constexpr double StagedMismatch = 0.1;
constexpr int TargetStages = 4;
/** A failed stage is made again with half its step, down to a step of 1/MinStageFraction, at most
 *  MaxStages stages (converged or not) in all. */
constexpr int MinStageFraction = 32;
constexpr int MaxStages = 24;
/** Repairs of stuck junctions per solve. */
constexpr int MaxRepairs = 20;

/** While alive, parallel regions started by this thread use one thread (if asked to). */
class SerialScope
{
public:
  explicit SerialScope(bool serial)
    : Saved(omp_get_max_threads())
  {
    if (serial)
    {
      omp_set_num_threads(1);
    }
  }
  ~SerialScope() { omp_set_num_threads(this->Saved); }
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

private:
  int Saved;
};

/** The largest angle error at junction v (1e300 if not finite). */
double AngleError(const Mesh& m, Index v)
{
  double a[3];
  JunctionAngles(m, v, a);
  double largest = 0.0;
  for (double x : a)
  {
    largest = std::max(largest, std::isfinite(x) ? std::abs(x - TwoPiOverThree) : 1e300);
  }
  return largest;
}

/** The junction with the largest angle error (a stuck solve repairs it). */
Index WorstJunction(const Mesh& m)
{
  Index worst = None;
  double largest = -1.0;
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    const double d = AngleError(m, v);
    if (d > largest)
    {
      largest = d;
      worst = v;
    }
  }
  return worst;
}

/** The junction of cell f with the largest angle error. */
Index WorstJunctionOf(const Mesh& m, Index f)
{
  Index worst = None;
  double largest = -1.0;
  const Index start = m.cells[f].halfEdge;
  Index h = start;
  do
  {
    const double d = AngleError(m, m.Origin(h));
    if (d > largest)
    {
      largest = d;
      worst = m.Origin(h);
    }
    h = m.Next(h);
  } while (h != start);
  return worst;
}

bool Straighten(Mesh& m, Index v);

/** Repairs each cell's worst junction (a flip, else its films straightened); a cell within a
 *  ring of the films of a junction repaired here waits for the next refusal (the repair moved
 *  it). True if any was repaired. flipsBefore: as T1Policy::Repair's. */
bool RepairCells(Mesh& m, T1Policy& t1, const std::vector<Index>& cells, int iteration, int flipsBefore = 2)
{
  bool repaired = false;
  std::vector<char> touched(m.NumberOfFaces(), 0);
  for (Index f : cells)
  {
    const Index v = touched[f] ? None : WorstJunctionOf(m, f);
    if (v == None || !(t1.Repair(m, v, iteration, flipsBefore) || Straighten(m, v)))
    {
      continue;
    }
    repaired = true;
    std::vector<Index> films;
    Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k, h = m.NextAround(h))
    {
      films.push_back(Mesh::FilmOf(h));
    }
    const std::vector<char> near = PatchAround(m, films, 1);
    for (Index g = 0; g < m.NumberOfFaces(); ++g)
    {
      touched[g] = touched[g] || near[g];
    }
  }
  return repaired;
}

/** Straightens the films of junction v; false (and nothing changed) if they were straight or
 *  straight films would leave a cell around it without area or looping (e.g. a lens). */
bool Straighten(Mesh& m, Index v)
{
  double saved[3];
  bool changed = false;
  Index h = m.junctions[v].halfEdge;
  for (int k = 0; k < 3; ++k, h = m.NextAround(h))
  {
    saved[k] = m.bulges[Mesh::FilmOf(h)];
    changed = changed || saved[k] != 0.0;
    m.bulges[Mesh::FilmOf(h)] = 0.0;
  }
  bool valid = true;
  for (int k = 0; k < 3; ++k, h = m.NextAround(h))
  {
    const Index f = m.Face(h);
    valid = valid && (m.IsGhost(f) ||
      (CellArea(m, f) > 0.0 && std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi));
  }
  if (changed && valid)
  {
    return true;
  }
  for (int k = 0; k < 3; ++k, h = m.NextAround(h))
  {
    m.bulges[Mesh::FilmOf(h)] = saved[k];
  }
  return false;
}
} // namespace

bool TraceNewton()
{
  static const bool on = std::getenv("FOAMVTK_TRACE_NEWTON") != nullptr;
  return on;
}

namespace
{
EquilibriumReport Solve(Mesh& m, const NewtonOptions& o)
{
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  EquilibriumReport r = Measure(m, o);
  r.failure = CheckSolvable(m, o);
  if (r.failure.empty() && !(o.t1.distance >= 0.0 && o.t1.newLength > 1.0))
  {
    r.failure = "T_dist must not be negative and a new film must be longer than T_dist";
  }
  std::unique_ptr<LinearSolver> solver;
  if (r.failure.empty())
  {
    solver = MakeLinearSolver(o.method == NewtonMethod::SaddlePoint ? MatrixKind::Indefinite
                                                                    : MatrixKind::PositiveDefinite,
      o.linearSolver, &r.failure);
  }
  if (!r.failure.empty())
  {
    r.converged = false;
    r.seconds = elapsed();
    return r;
  }
  // The saddle point drops one cell's area constraint on a torus (it follows from the others): its
  // cell then carries any difference between Lx*Ly and the exact sum of the targets.
  BalancePeriodicTargets(m);
  bool estimated = false;
  if (o.method == NewtonMethod::SaddlePoint && o.startEstimate && !r.converged && EqualPressures(m))
  {
    estimated = EstimateStartPressures(m, o.gamma);
    if (estimated)
    {
      r = Measure(m, o);
    }
  }
  const SerialScope threads(2 * m.NumberOfJunctions() + m.NumberOfFaces() + m.NumberOfFilms() < ParallelUnknowns);
  std::unique_ptr<NewtonSystem> system = o.method == NewtonMethod::SaddlePoint
    ? MakeSaddlePointSystem(m, o, *solver)
    : MakeLevenbergMarquardtSystem(m, o, *solver);
  T1Policy t1(o.t1, m, o.gamma);
  int patches = 0, patchFactorizations = 0, residualPatches = 0, patchRepairs = 0;

  auto count = [&]() {
    r.t1Flips = t1.Flips();
    r.t1Refused = t1.Refused();
    r.t1FlipBacks = t1.FlipBacks();
    r.t1Batches = t1.Batches();
    r.t1LargestConvergedBatch = t1.LargestConvergedBatch();
    r.t2Removals = t1.T2();
    r.lensRemovals = t1.Lenses();
    r.factorizations = system->Factorizations;
    r.analyses = system->Analyses;
    r.chordSteps = system->ChordSteps;
    r.chordStepsAfterFlips = system->ChordStepsAfterFlips;
    r.regionalSteps = system->RegionalSteps;
    r.inertiaFreeSteps = system->InertiaFreeSteps;
    r.patches = patches;
    r.patchFactorizations = patchFactorizations;
    r.residualPatches = residualPatches;
    r.patchRepairs = patchRepairs;
    r.startEstimated = estimated;
  };
  bool rebuild = true;
  int repairs = 0;
  int it = 0;
  for (; it < o.maxIterations && !r.converged; ++it)
  {
    if (rebuild)
    {
      IterationResult built;
      if (!system->Rebuild(built))
      {
        r.failure = built.failure;
        r.stoppedByLimit = built.limit;
        break;
      }
      rebuild = false;
    }
    const IterationResult step = system->Iterate();
    // After a repair: the small cells it left go, and the topology is new.
    auto afterRepair = [&]() {
      t1.RemoveSmallCells(m, it);
      ++repairs;
      rebuild = true;
      r = Measure(m, o);
      count();
    };
    if (!step.failure.empty())
    {
      r = Measure(m, o);
      r.failure = step.failure;
      r.stoppedByLimit = step.limit;
      break;
    }
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      m.WrapJunction(v);
    }
    r = Measure(m, o);
    // The flips of a converged network disturb it around them most: the cells there are relaxed
    // first with the rest held (a small system), and the whole network then starts from that.
    // More due films than a patch takes flip PatchFlips at a time, shortest first, each chunk's
    // patch relaxed before the next chunk is chosen (the rest of the network is still at rest).
    // Batches need not wait for the last iterations of a convergence: once the network has
    // settled (T1Options::settledAngle) its due films are known (measured: 30 Figure-6 steps
    // 739 / 715 -> 646 / 608 factorizations, the first raw free 10,000-cell start 85 -> 56).
    const bool batches = o.method == NewtonMethod::SaddlePoint && o.t1.schedule == T1Schedule::Batch;
    const bool settled = batches && o.t1.settledAngle > 0.0 && r.maxAngleError <= o.t1.settledAngle &&
      r.maxAreaError <= o.t1.settledArea;
    const bool chunked = batches && o.t1.patchRings > 0 && (r.converged || settled);
    const IterationState state{ it, r.converged, step.stalled, settled };
    const int limit = chunked ? PatchFlips : std::numeric_limits<int>::max();
    // Flips, and the small cells they leave with two or three sides (T1Options::t2Area:
    // measured: a 40,000-cell coarsening step 52 -> 16 factorizations, a 10^5-cell one 49 -> 16).
    auto flip = [&]() {
      const int flipped = t1.Update(m, state, limit);
      if (flipped > 0)
      {
        t1.RemoveSmallCells(m, it);
      }
      return flipped;
    };
    // After flips: the cells around the films just flipped relaxed first with the rest held
    // (patch: once; chunks: then the next due films' too, as long as every part of the patch
    // converged or collapsed), and the whole network rebuilt.
    auto relaxFlips = [&](bool patch, bool chunks) {
      for (bool more = patch; more;)
      {
        const PatchResult p = RelaxPatchParts(
          m, o, PatchAround(m, t1.LastFlipped(), o.t1.patchRings), PatchIterations);
        patches += 1;
        patchFactorizations += p.factorizations;
        if (TraceNewton())
        {
          std::fprintf(stderr, "flip patch: %zu flips, %d unknowns, %d of %d parts converged, "
            "%d collapsed\n", t1.LastFlipped().size(), p.unknowns, p.partsConverged, p.parts,
            p.partsCollapsed);
        }
        // A part that does not converge is left at its flips' state: the whole network goes on.
        // A part whose film collapsed goes on with that film's flip.
        more = chunks && p.partsConverged + p.partsCollapsed == p.parts &&
          !(o.maxSeconds > 0.0 && elapsed() > o.maxSeconds) && flip() > 0;
      }
      rebuild = true;
      system->Flipped();
      r = Measure(m, o);
      count();
    };
    if (flip() > 0)
    {
      relaxFlips(chunked, chunked);
    }
    else
    {
      if (o.residualPatches && step.accepted && !r.converged)
      {
        // The residual of a coarsening step's start is soon concentrated at a few places (after
        // the first Newton step, 1 % of the equations carry 85-100 % of its square: the cells
        // next to the ones that vanished, small cells, tangles): those places are relaxed with
        // the rest held, as around flips, and the whole network goes on from there if that
        // at least halved the residual (else the state is put back).
        const std::vector<Index> hot = system->HotCells(ResidualPatchShare, ResidualPatchEquations);
        if (!hot.empty())
        {
          const double before = system->AssembledResidual(); // as HotCells saw it
          StateCopy saved;
          saved.Save(m, true); // the patch wraps the junctions it moved (Mesh::WrapJunction)
          const PatchResult p = RelaxPatchParts(
            m, o, PatchAroundCells(m, hot, ResidualPatchRings), PatchIterations);
          patches += 1;
          patchFactorizations += p.factorizations;
          // The parts that did not converge (or collapse) are as they were.
          const bool some = p.partsConverged + p.partsCollapsed > 0;
          const double after = some ? system->Residual() : before;
          // A part whose film collapsed is kept whatever the residual: the film flips now.
          const bool kept = some && (after <= ResidualPatchGain * before || p.partsCollapsed > 0);
          if (TraceNewton())
          {
            std::fprintf(stderr, "residual patch: %zu cells, %d unknowns, %d iterations, %d of %d "
              "parts converged, %d collapsed, residual %.3g -> %.3g: %s\n", hot.size(), p.unknowns,
              p.iterations, p.partsConverged, p.parts, p.partsCollapsed, before, after,
              kept ? "kept" : (some ? "undone" : "not converged"));
          }
          if (kept)
          {
            ++residualPatches;
            system->Relaxed();
            if (p.partsCollapsed > 0 && flip() > 0)
            {
              relaxFlips(o.t1.patchRings > 0, false);
              continue;
            }
          }
          else if (some)
          {
            saved.Restore(m);
          }
          if (!p.converged && !p.tangled.empty() && t1.Active() && repairs < MaxRepairs &&
            RepairCells(m, t1, p.tangled, it, 1))
          {
            // The patch was refused at cells that loop at every trial (in a few cheap
            // factorizations): the whole network would meet them too, after some iterations at
            // a raised shift. They are repaired now, as after the whole network's refusal but
            // by films that have not flipped in this solve (otherwise five films flipped back
            // in a raw 500-cell start; measured: the second 10^5-cell coarsening step 23 -> 15
            // factorizations).
            ++patchRepairs;
            if (TraceNewton())
            {
              std::fprintf(stderr, "residual patch: %zu tangled cells repaired\n", p.tangled.size());
            }
            afterRepair();
            continue;
          }
          r = Measure(m, o);
        }
      }
      count();
      if (!step.accepted)
      {
        // Stuck (films crossing, a cell folded over its neighbours): repair the junction with the
        // largest angle error by flipping its shortest film that may flip, or else by
        // straightening its films, and go on. When the refusal names the cells that looped at
        // every trial, each of them gets its own worst junction repaired, all in one go (they
        // are often far apart: a 100,000-cell step had ten such cells, repaired one per refused
        // iteration before).
        bool repaired = false;
        if (t1.Active() && repairs < MaxRepairs)
        {
          repaired = RepairCells(m, t1, step.tangled, it);
          const Index v = repaired ? None : WorstJunction(m);
          repaired = repaired || (v != None && (t1.Repair(m, v, it) || Straighten(m, v)));
        }
        if (repaired)
        {
          afterRepair();
          continue;
        }
        r.failure = Cat("no step lowers the residual (", system->Worst(), "); ", LargestErrors(m));
        ++it;
        break;
      }
    }
    if (o.maxSeconds > 0.0 && elapsed() > o.maxSeconds && !r.converged)
    {
      r.failure = Cat("time limit reached; ", LargestErrors(m));
      r.stoppedByLimit = true;
      ++it;
      break;
    }
  }
  system->Finish();
  r.sweeps = it;
  count();
  if (!r.converged && r.failure.empty())
  {
    const std::string stuck = t1.Stuck(m);
    r.failure = Cat("iteration limit reached; ", stuck.empty() ? std::string() : stuck + "; ",
      LargestErrors(m));
  }
  r.seconds = elapsed();
  return r;
}
/** The targets reached by continuation from the start's own areas, when some cell's area is more
 *  than StagedMismatch off its target (`spent`: seconds already used of o.maxSeconds). Stage k's
 *  targets lie on the geometric path from^(1-t) to^t (on a torus rescaled to the box's area), so
 *  that a cell that has to shrink 5 times shrinks by the same factor in every stage (a straight
 *  path leaves it half its area to lose in the last of four). t goes in steps of 1/TargetStages;
 *  a stage that fails is made again from the last stage's equilibrium with half the step (at
 *  least 1/MinStageFraction), and after a stage that converged the step doubles back towards
 *  1/TargetStages; at most MaxStages stages in all. True if the targets were reached: m is then
 *  their equilibrium and `out` its report with the work and the flips of all stages (`stages`
 *  how many converged); false: `out` has their work (m is left at a stage's state). */
bool StagedRelax(Mesh& m, const NewtonOptions& o, double spent, EquilibriumReport& out)
{
  std::vector<double> from(m.NumberOfFaces(), 0.0), to(m.NumberOfFaces(), 0.0);
  double worst = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      from[f] = CellArea(m, f);
      to[f] = m.cells[f].targetArea;
      worst = std::max(worst, std::abs(from[f] / to[f] - 1.0));
      if (!(from[f] > 0.0) || !(to[f] > 0.0))
      {
        return false; // no geometric path (a turned-over or empty cell): not this way
      }
    }
  }
  if (!(worst > StagedMismatch))
  {
    return false;
  }
  const double full = 1.0 / TargetStages, least = 1.0 / MinStageFraction;
  auto setTargets = [&](Mesh& mesh, double t) {
    for (Index f = 0; f < mesh.NumberOfFaces(); ++f)
    {
      if (!mesh.IsGhost(f))
      {
        mesh.cells[f].targetArea = t >= 1.0 ? to[f] : from[f] * std::pow(to[f] / from[f], t);
      }
    }
    if (t < 1.0)
    {
      BalancePeriodicTargets(mesh); // on a torus, in proportion to the box's area
    }
  };
  EquilibriumReport sum;
  Mesh reached = m; // the last stage's equilibrium (at first the start)
  double t = 0.0, step = full;
  int converged = 0;
  for (int attempt = 0; attempt < MaxStages; ++attempt)
  {
    const double next = std::min(1.0, t + step);
    const bool last = next >= 1.0 - 1e-12;
    m = reached;
    setTargets(m, last ? 1.0 : next);
    NewtonOptions stage = o;
    stage.t1.t2Area = 0.0; // the targets of the stages are per cell (from, to): no cell vanishes
    if (o.maxSeconds > 0.0)
    {
      const double left = o.maxSeconds - spent - sum.seconds;
      if (!(left > 0.0))
      {
        break;
      }
      stage.maxSeconds = left;
    }
    const EquilibriumReport r = Solve(m, stage);
    sum.AddWork(r);
    sum.AddFlips(r);
    if (!r.converged)
    {
      if (r.stoppedByLimit)
      {
        break; // out of time or memory: a shorter stage would not be let through either
      }
      step *= 0.5;
      if (step < least * (1.0 - 1e-12))
      {
        break;
      }
      continue;
    }
    ++converged;
    if (last)
    {
      out = r; // the equilibrium's measures, with every stage's work and flips
      out.ClearWorkAndFlips();
      out.AddWork(sum);
      out.AddFlips(sum);
      out.stages = converged;
      return true;
    }
    t = next;
    reached = m;
    step = std::min(full, 2.0 * step);
  }
  out = sum;
  return false;
}
} // namespace

EquilibriumReport RelaxNewton(Mesh& m, const NewtonOptions& o)
{
  if (o.method != NewtonMethod::SaddlePoint || !o.fallback)
  {
    return Solve(m, o);
  }
  const Mesh start = m;
  EquilibriumReport r = Solve(m, o);
  if (r.converged || r.stoppedByLimit || !CheckSolvable(start, o).empty())
  {
    return r;
  }
  // A start far from its targets (e.g. polydisperse targets on a Poisson-Voronoi network: a cell
  // that has to lose most of its area): the targets are reached in stages from the start's own
  // areas (continuation), each stage's equilibrium the next one's start.
  {
    Mesh staged = start;
    EquilibriumReport stages;
    if (StagedRelax(staged, o, r.seconds, stages))
    {
      m = std::move(staged);
      stages.AddWork(r);
      return stages;
    }
    r.AddWork(stages); // the failed stages' work counts
  }
  if (!o.levenbergMarquardtFallback)
  {
    return r; // the saddle point's state, as when Levenberg-Marquardt is refused below
  }
  // The saddle point's globalization is fragile on some starts far from equilibrium (e.g. a cell
  // that has to lose most of its area in one step); Levenberg-Marquardt's is not. From the same
  // start, with the same options and its own T1 schedule.
  const EquilibriumReport first = r;
  Mesh reached = std::move(m);
  m = start;
  NewtonOptions lm = o;
  lm.method = NewtonMethod::LevenbergMarquardt;
  lm.t1.schedule = T1Schedule::EachIteration;
  lm.linearSolver = LinearBackend::Auto;
  lm.maxSeconds = o.maxSeconds > 0.0 ? std::max(o.maxSeconds - first.seconds, 1e-3) : 0.0;
  // The normal equations square the sparsity: on a network they make dense (a cell of 10^4
  // sides) one factorization would take hours. A planar network's nested-dissection factor costs
  // a few hundred n^1.5 operations (n unknowns); allow 10^4 n^1.5, and at least 10^12 (about a
  // minute here), unless told otherwise.
  if (lm.maxFactorFlops <= 0.0)
  {
    const double n = 2.0 * start.NumberOfJunctions() + start.NumberOfFilms();
    lm.maxFactorFlops = std::max(1e12, 1e4 * std::pow(n, 1.5));
  }
  r = Solve(m, lm);
  if (!r.converged && r.stoppedByLimit && r.sweeps == 0)
  {
    // Refused at once (too large): the saddle point's state and report stay, saying so.
    const std::string why = r.failure;
    m = std::move(reached);
    r = first;
    r.failure = Cat(first.failure, "; Levenberg-Marquardt not attempted: ", why);
    return r;
  }
  r.fallback = true;
  r.AddWork(first);
  if (!r.converged)
  {
    r.failure = Cat("the saddle point: ", first.failure, "; then Levenberg-Marquardt: ", r.failure);
  }
  return r;
}

} // namespace foam
