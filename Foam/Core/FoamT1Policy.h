/**
 * @file FoamT1Policy.h
 * @brief When films flip (T1) during a relaxation, and how a flip that would tangle the network
 * is undone.
 *
 * A film whose junctions come closer than T_dist flips (FOAM-PHYSICS.md). During a relaxation
 * films shorten and lengthen, so when the rule is applied decides how many films flip:
 *  - Batch (the default, as Surface Evolver is used: relax, then `t1_edgeswap` every short edge,
 *    relax again): the solve converges in its topology, or cannot (a film collapses towards zero
 *    length, which no equilibrium of that topology has), and then every film shorter than T_dist
 *    flips (in a converged network, for the saddle point with patches, at most 16 at a time:
 *    see Patches); the solve converges again. A film between T_dist / 2 and T_dist is due only
 *    once the solve has shortened it (by ShrinkFraction T_dist): a film that rests there (e.g.
 *    one a flip made in an earlier solve, which relaxed to 0.9 T_dist) is not flipped back and
 *    forth from one coarsening step to the next. A film of the start that is short but lengthens
 *    on the way to equilibrium never flips, and a flip never lands in the middle of a converging
 *    solve before it has settled: for the saddle point a network whose angles are within
 *    settledAngle degrees and areas within settledArea counts as converged, so that the batch
 *    does not wait for the last one or two iterations of the convergence (they move films by far
 *    less than T_dist, and the batch sends the residual back up whatever they did).
 *  - EachIteration (the earlier rule, kept for the Levenberg-Marquardt reference): after every
 *    iteration a film shorter than T_dist that has shrunk in two successive iterations flips; a
 *    new film rests `cooldown` iterations.
 * In both, a film that a flip of the same solve made flips back only below T_dist / 2
 * (hysteresis) and at most MaxFlipsPerFilm times in all (no film flips back and forth for ever);
 * the report counts flip-backs and refusals. In the batch schedule the five films a flip moves
 * keep their curvature (their bulges follow Laplace's law over their new chords, the new film's
 * too), a better start than straight or stale arcs. A flip that would make one of its four cells loop
 * (CellTurning other than 2 pi) is undone from a local snapshot (T1Undo) and retried with a new
 * film of half and of twice the length.
 *
 * Patches: flips in a converged network (a warm frame, a coarsening step) leave it in
 * equilibrium except around the flips, where the new films are far from theirs (angle errors of
 * 10-20 degrees). Newton on the whole network from there takes short, shifted steps. So the
 * saddle-point solver first relaxes the cells within `patchRings` rings of the flips' four cells
 * with everything else held (FoamNewtonSystem.h's RelaxPatch, a system of a few hundred to a few
 * thousand unknowns), then the whole network: its residual is then spread thinly over the
 * patch's boundary (about 1-3 degrees at 3-6 rings, decaying slowly: a foam's elastic response
 * is long-ranged), and full Newton steps (with a second-order correction where the areas' curvature
 * refuses them) converge in 2-3 iterations instead of 5.
 */
#ifndef FoamT1Policy_h
#define FoamT1Policy_h

#include "FoamMesh.h"

#include <string>
#include <vector>

namespace foam
{

enum class T1Schedule
{
  Batch,        ///< converge (or stall on a collapsing film), flip the due films, converge again
  EachIteration ///< flip due films that shrank in two successive iterations, after every iteration
};

const char* T1ScheduleName(T1Schedule s);
/** Parses "batch" or "each-iteration"; false otherwise. */
bool ParseT1Schedule(const std::string& text, T1Schedule& out);

struct T1Options
{
  double distance = 0.0; ///< T_dist: films shorter than this flip (0: no flips)
  double newLength = 1.5; ///< length of a new film, in units of the distance (> 1)
  int cooldown = 5;      ///< EachIteration: iterations during which a new film may not flip
  T1Schedule schedule = T1Schedule::Batch;
  /** Batch, saddle point: the due films of a converged network flip in chunks (FoamNewton.cxx),
   *  and after each chunk the cells within this many rings around its flips are relaxed first
   *  with the rest held (0: not, and all due films flip in one batch). */
  int patchRings = 2;
  /** Cells that the flips of the solve leave with two or three sides and a target area at most
   *  this vanish at once (T2, or the lens rule; FoamTopology.h RemoveCell) instead of staying
   *  in the solve until the next coarsening step: such a cell, far below its equilibrium size,
   *  makes the system indefinite around it (coarsening sets T_area; 0: no cell vanishes). */
  double t2Area = 0.0;
  /** Batch, saddle point: the network counts as settled, and its due films flip as in a
   *  converged one, once its largest angle error (degrees) and largest relative area error are
   *  at most these (settledAngle 0: only at convergence). The last one or two iterations of a
   *  convergence move films by far less than T_dist; a batch after them would only start over
   *  from a residual they had no part in. Measured (one core, old and new side by side): 30
   *  Figure-6 steps from the relaxed free 10,000-cell networks of seeds 1 and 2, 739 / 715 ->
   *  646 / 608 factorizations, the same T1 and T2 counts to 0.2 % (7,236 / 5,365 -> 7,230 /
   *  5,368 for seed 1); raw 10,000-cell starts 85 / 69 -> 56 / 69 factorizations free, 89 -> 85
   *  periodic; warm frames 4 -> 3. 3 degrees and 3e-2 saved about as much (616 / 622), 10
   *  degrees and 0.1 more (544), 0.3 and 3e-3 less (663). */
  double settledAngle = 1.0;
  double settledArea = 1e-2;
};

/** What the solver says of its last iteration. */
struct IterationState
{
  int iteration = 0;
  bool converged = false; ///< the tolerances hold in this topology
  bool stalled = false;   ///< no progress: the step was cut far back or refused
  /** Batch: close enough to the tolerances that the due films are known (T1Options::settled*):
   *  they flip as in a converged network. */
  bool settled = false;
};

/** The T1 flips of one relaxation (see above). */
class T1Policy
{
public:
  static constexpr int MaxFlipsPerFilm = 4;

  /** With gamma > 0 (Batch), the films a flip moves take their bulges from Laplace's law. */
  T1Policy(const T1Options& options, const Mesh& mesh, double gamma = 0.0);

  bool Active() const { return this->Options.distance > 0.0; }

  /** After an iteration: flips the films that are due now, shortest first and at most `limit`
   *  of them; returns how many flipped. */
  int Update(Mesh& mesh, const IterationState& state, int limit = 1 << 30);

  /** Batch: a film between T_dist / 2 and T_dist is due once the solve has shortened it by this
   *  fraction of T_dist. */
  static constexpr double ShrinkFraction = 0.2;

  /** Batch: a due film below this fraction of T_dist that is still shrinking is collapsing (its
   *  topology has no equilibrium with it) and flips without waiting for convergence. */
  static constexpr double CollapsingFraction = 0.25;
  /** A film below this fraction of T_dist has collapsed and flips at once, shrinking or not. */
  static constexpr double CollapsedFraction = 1e-3;

  /** After flips: the cells that Options.t2Area makes vanish (smallest target first; see
   *  T1Options), removed. The state of each film that stays follows it (films are renumbered;
   *  a film is known by its four cells' BubbleIds, and one whose cells changed starts afresh);
   *  LastFlipped() is renumbered and gets the films of the removed cells' neighbours. Returns
   *  how many cells vanished. */
  int RemoveSmallCells(Mesh& mesh, int iteration);

  /** A stuck junction: flips its shortest film that may flip and has flipped fewer than
   *  `flipsBefore` times in this solve (2: once at most; 1: never, so no flip goes back). False
   *  if none could. */
  bool Repair(Mesh& mesh, Index junction, int iteration, int flipsBefore = 2);

  int Flips() const { return this->FlipCount; }
  int Refused() const { return this->RefusedCount; }
  int FlipBacks() const { return this->FlipBackCount; }
  int Batches() const { return this->BatchCount; }
  /** Three-sided and two-sided cells that RemoveSmallCells removed. */
  int T2() const { return this->T2Count; }
  int Lenses() const { return this->LensCount; }
  /** The most films one Update flipped in a converged network. */
  int LargestConvergedBatch() const { return this->LargestConverged; }
  /** The films of the last Update's flips (their new films). */
  const std::vector<Index>& LastFlipped() const { return this->Flipped; }

  /** A film below 1e-3 T_dist that can no longer flip (its flips are used up, or a rule refuses
   *  it): the relaxation cannot converge in this topology. A description, or empty. */
  std::string Stuck(const Mesh& mesh) const;

private:
  double Length(const Mesh& mesh, Index e) const;
  bool Due(Index e, double length) const;
  /** The T1 of film e if it leaves its four cells simple loops (retried at half and double
   *  length, undone otherwise); counts it. */
  bool TryFlip(Mesh& mesh, Index e, int iteration);

  T1Options Options;
  double Gamma = 0.0;
  std::vector<double> LastLength;
  std::vector<double> StartLength; ///< at the start of the solve, or when its flip made it
  std::vector<int> Shrinks;
  std::vector<int> FlipsOf;
  std::vector<int> BornAt;
  int FlipCount = 0;
  int RefusedCount = 0;
  int FlipBackCount = 0;
  int BatchCount = 0;
  int LargestConverged = 0;
  int T2Count = 0;
  int LensCount = 0;
  int LastBatch = -1000000; ///< the iteration of the last batch
  std::vector<Index> Flipped;
};

} // namespace foam

#endif
