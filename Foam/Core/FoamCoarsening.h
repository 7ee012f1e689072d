/**
 * @file FoamCoarsening.h
 * @brief Coarsening in time: gas exchange, topological events, equilibrium (one step).
 *
 * One step (FOAM-PHYSICS.md, "Coarsening"):
 *  1. Gas exchange changes the target areas over dt (FoamGasExchange.h: imposed, diffusion or
 *     none).
 *  2. Topological events: first the cells listed in CoarseningOptions::collapse are collapsed
 *     (forced); then a cell with two or three sides whose target area is at most T_area is
 *     removed (FoamTopology.h's RemoveCell: T2, or the lens rule); a cell of more sides whose target
 *     has fallen to T_area / 10 or below (it shrank faster than its films could flip) is collapsed
 *     by T1 flips of its shortest films and a final removal. A removed cell's target goes to its
 *     neighbours. Refused events are counted; a refused cell keeps a target of at least
 *     T_area / 10 so that the network stays valid.
 *  3. Equilibrium (RelaxNewton, FoamNewton.h), with T1 flips of films shorter than T_dist.
 * The run has ended when a free cluster is down to two cells (a double bubble) or one, or a
 * periodic foam to three (the fewest a torus can hold) or to hexagons only (stationary: a run
 * from 300 cells reached four hexagons). FoamCoarseningRun.h drives a whole run.
 */
#ifndef FoamCoarsening_h
#define FoamCoarsening_h

#include "FoamGasExchange.h"
#include "FoamNewton.h"

#include <cstdint>
#include <string>
#include <vector>

namespace foam
{

struct CoarseningOptions
{
  GasExchange gas;       ///< the gas exchange model and its kappa
  double dt = 1.0;       ///< time step
  double t2Area = 0.05;  ///< T_area: two- and three-sided cells at or below it vanish
  /** BubbleIds to collapse (CollapseCell) in the step, before the other events (the caller
   *  clears the list afterwards if it is meant for one step). Unknown ids are counted as refused. */
  std::vector<std::int64_t> collapse;
  /** A step that fails is made again in 2, 4, ... up to this many parts of dt (a power of 2;
   *  1: never; CoarseningStep). */
  int maxStepParts = 4;
  /** The equilibrium of each step: gamma, tolerances, T1 flips (t1.distance = T_dist, required
   *  > 0), Newton iterations per step (maxIterations) and the time and memory limits. */
  NewtonOptions newton;
  CoarseningOptions()
  {
    this->newton.t1.distance = 0.05;
    this->newton.maxIterations = 100;
  }
};

/** Why the options are impossible, or empty. */
std::string CheckCoarseningOptions(const CoarseningOptions& options);

/** What one step did. */
struct StepReport
{
  int t2 = 0;          ///< three-sided cells removed
  int lenses = 0;      ///< two-sided cells removed
  int collapses = 0;   ///< cells of more sides collapsed (their flips are in collapseFlips)
  int collapseFlips = 0;
  int refused = 0;     ///< events a rule refused
  EquilibriumReport equilibrium; ///< the solve, with its T1 flips
  /**
   * When the solve failed (not by a time or memory limit) and a film has shrunk to nothing
   * (below 1e-6 T_dist) whose T1 would put one cell on both
   * sides of the new film (a cell bordering itself: wrapped around the torus, or the ghost cut in
   * two), which no network of this model holds: why, and the run cannot go on (see
   * BlockedByTopology). Empty otherwise.
   */
  std::string blocked;
  /** The network the step left fails Validate (FoamValidate.h): its summary; empty when valid. */
  std::string invalid;
  /** 1, or the number of parts of dt the step was made in after the whole step failed (2 or
   *  4; CoarseningStep): its events are the parts' together. */
  int parts = 1;
  double seconds = 0.0;
  int T1() const { return this->equilibrium.t1Flips + this->collapseFlips; }
  int T2() const { return this->t2 + this->lenses + this->collapses; }
};

/**
 * Films shorter than t1Distance whose T1 is refused because the same cell lies at both ends
 * (FoamTopology.h): such a film cannot flip, so its cells cannot reach an equilibrium; on a torus
 * this is how the last handful of cells ends (a cell would have to wrap around the torus). A
 * one-line description of the first, or empty.
 */
std::string BlockedByTopology(const Mesh& mesh, double t1Distance);

/** True when nothing is left to coarsen (see above); `why` says what is left. */
bool CoarseningEnded(const Mesh& mesh, std::string* why = nullptr);

/**
 * Makes a network ready to be the start of a run: relaxes it (with 4 x maxIterations) unless it
 * already is an equilibrium to the tolerances, and canonicalizes its stored half-edges (so that
 * the run from memory and the run from the file it is written to are the same). Returns the
 * report of the state reached; not converged means it cannot start a run.
 */
EquilibriumReport PrepareStart(Mesh& mesh, const CoarseningOptions& options);

/**
 * One step (see above). Returns the report; report.equilibrium.converged says whether the step
 * reached equilibrium (report.equilibrium.failure says why not), report.invalid whether the
 * network it left is invalid.
 * A step that reaches no equilibrium (not at a time or memory limit, not blocked by the
 * topology) or leaves an invalid network is made again from its start in 2, then 4 parts of
 * dt (up to options.maxStepParts), each part a step of its own (report.parts; the chosen cells
 * collapse in the first): the same as running those shorter steps one by one. The whole step is
 * tried first without the saddle point's fallbacks (NewtonOptions::fallback), the parts with
 * its target stages but not Levenberg-Marquardt (NewtonOptions::levenbergMarquardtFallback); if
 * they all fail, the whole step is made once more with both (when the options allow them), and
 * the report and the state are that whole step's (or the first attempt's, without them). The
 * report's work (iterations, factorizations, solve seconds) includes the attempts not kept.
 * `start`, when the caller keeps one, is a copy of `mesh` as it is before the step (the step
 * then makes no copy of its own).
 */
StepReport CoarseningStep(Mesh& mesh, const CoarseningOptions& options,
  const Mesh* start = nullptr);

} // namespace foam

#endif
