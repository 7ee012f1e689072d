/**
 * @file FoamEquilibrium.h
 * @brief The quasi-static equilibrium of Kelager & Erleben: options and reports shared by the
 * solvers, the measure of a state, and the paper's blocked Gauss-Seidel Newton solver.
 *
 * The equations are in FoamEquations.h; the global Newton solvers in FoamNewton.h.
 *
 * The paper's solver (sections 4.1 and 4.2): nonlinear blocked Gauss-Seidel over the junctions; a
 * block holds the junction's x and y, the pressures of its (up to) three real cells and the
 * bulges of its three films; its equations are the three area equations, two angle equations and
 * the three Laplace equations; its Jacobian comes from central differences whose step is halved
 * until two successive estimates agree; each block system is solved by SVD, so that singular
 * blocks (e.g. a junction on the ghost, whose ghost row and column vanish, eq. 15) do not break
 * it.
 */
#ifndef FoamEquilibrium_h
#define FoamEquilibrium_h

#include "FoamEquations.h"
#include "FoamMesh.h"

#include <string>
#include <vector>

namespace foam
{

/** What every solver shares: the film tension, the tolerances of an equilibrium, a time limit. */
struct SolveOptions
{
  double gamma = 0.00025;         ///< film tension (paper's convention: p_i - p_j = 2 gamma / r)
  double areaTolerance = 1e-9;    ///< largest relative area error |A - A*| / A* at convergence
  double angleTolerance = 1e-7;   ///< largest angle error (radians) at convergence
  double turningTolerance = 1e-4; ///< largest turning-identity error (radians) at convergence
  double maxSeconds = 0.0;        ///< time limit (0: none)
};

/** The paper's blocked Gauss-Seidel. */
struct GaussSeidelOptions : SolveOptions
{
  int maxSweeps = 20000;           ///< sweep limit
  double jacobianStep = 1e-4;      ///< first central-difference step (relative to the unknown's scale)
  double jacobianAgreement = 1e-6; ///< successive Jacobian estimates must agree this well (relative)
  /** Sweep colour by colour (junctions sharing no real cell together, in parallel) instead of in
   *  index order. */
  bool coloured = false;
};

/** What a solve did and where it ended. */
struct EquilibriumReport
{
  int sweeps = 0; ///< Newton iterations, or Gauss-Seidel sweeps (gaussSeidel)
  bool gaussSeidel = false; ///< counted in sweeps of the paper's Gauss-Seidel
  double seconds = 0.0;
  double maxAreaError = 0.0;   ///< relative
  double meanAreaError = 0.0;  ///< relative
  double maxAngleError = 0.0;  ///< degrees
  double meanAngleError = 0.0; ///< degrees
  double maxLaplaceError = 0.0; ///< largest |sin(theta) - k L / 2| over the films
  /** Largest |turning residual| / (2 gamma) over the cells (radians of turning, FOAM-PHYSICS.md). */
  double maxTurningError = 0.0;
  double energy = 0.0;         ///< 2 gamma * total film length
  bool converged = false;
  int t1Flips = 0;
  int t1Refused = 0; ///< short films that FoamTopology.h's rules kept from flipping
  int t1FlipBacks = 0; ///< flips of a film that an earlier flip of the same solve had made
  int t1Batches = 0; ///< batches (or chunks) of flips (FoamT1Policy.h)
  int t1LargestConvergedBatch = 0; ///< the most films one batch of a converged network flipped
  /** Three- and two-sided cells that flips of the solve made and that vanished at once
   *  (T1Options::t2Area; FoamT1Policy.h RemoveSmallCells). */
  int t2Removals = 0;
  int lensRemovals = 0;
  int factorizations = 0; ///< Newton: numerical factorizations
  int analyses = 0;       ///< Newton: symbolic analyses (one per topology)
  int chordSteps = 0;     ///< Newton: steps made without a factorization of their own (chord steps)
  int chordStepsAfterFlips = 0; ///< ... of them, with a factorization made before flips
  /** Newton: steps cut short by a few tangling cells after which the shift grew around those
   *  cells only (NewtonOptions::regionalShift). */
  int regionalSteps = 0;
  /** Newton: steps of the whole network taken from a factorization with more negative
   *  eigenvalues than a stable foam's, its step curving upwards (NewtonOptions::inertiaFreeSteps). */
  int inertiaFreeSteps = 0;
  /** Newton: patches relaxed with the rest held: the cells around chunks of flips
   *  (FoamT1Policy.h) and where the residual was concentrated (NewtonOptions::residualPatches). */
  int patches = 0;
  int patchFactorizations = 0; ///< ... the factorizations of their (small) systems
  int residualPatches = 0; ///< ... of them, residual patches that were kept
  /** Residual patches refused at cells that looped at every trial, whose cells were repaired
   *  then (NewtonOptions::residualPatches). */
  int patchRepairs = 0;
  /** The saddle-point solve failed and Levenberg-Marquardt solved from its start (FoamNewton.h). */
  bool fallback = false;
  /** The saddle-point solve failed and then reached the targets in this many stages from the
   *  start's own areas (FoamNewton.h; 0: not staged). */
  int stages = 0;
  /** Newton: the start's pressures and arcs came from EstimateStartPressures. */
  bool startEstimated = false;
  std::string failure; ///< empty, or why and where the solve failed
  /** The solve stopped at a limit it was given (time, factor memory), not at a property of the
   *  state: a caller may not read anything about the foam into such a failure. */
  bool stoppedByLimit = false;
  std::string ToString() const;
  /** Adds the work of `part` (iterations, time, factorizations, analyses, patches). */
  void AddWork(const EquilibriumReport& part);
  /** Adds the flips of `part` (flips, refusals, flip-backs, batches, the cells that vanished;
   *  the largest batch). */
  void AddFlips(const EquilibriumReport& part);
  /** Sets the work and the flips to none (e.g. before adding those of several solves). */
  void ClearWorkAndFlips();
};

/**
 * Why no solver can start on this state, or empty: gamma not positive, periodic target areas that
 * do not fill the rectangle, non-finite positions or pressures, bulges outside (-pi, pi).
 */
std::string CheckSolvable(const Mesh& mesh, const SolveOptions& options);

/** Where the state is worst: the cell with the largest area error, the junction with the largest
 *  angle error (for failure reports). */
std::string LargestErrors(const Mesh& mesh);

/** Residuals of the current state (no solve): areas, angles, Laplace, energy. Non-finite errors
 *  are reported as 1e300, never NaN. */
EquilibriumReport Measure(const Mesh& mesh, const SolveOptions& options);

/**
 * Sets each film's bulge from the pressures by sin(theta) = k L / 2, keeping its current branch
 * (minor or major arc). Films whose |k L / 2| exceeds 1 (no such arc) become semicircles; returns
 * how many.
 */
int BulgesFromPressures(Mesh& mesh, double gamma);

/** Whether every real cell has the same pressure (a raw network, straightened films, imported
 *  polygons: nothing about the pressures is known yet). */
bool EqualPressures(const Mesh& mesh);

/**
 * A start for the saddle point where the pressures are unknown: with the junctions where they
 * are, the pressures for which every real cell obeys the turning identity (TurningResidual) with
 * Laplace-Young arcs, i.e. sum_h theta_h = pi (6 - n) / 6 over its films with sin(theta_h) = L_h
 * (p_f - p_g) / (4 gamma) (the junctions' 120 degrees on average around each cell); then each
 * film's arc from them (BulgesFromPressures). Solved by Newton over the cells' pressures (the
 * ghost's held, or on a torus the last cell's; its first step from equal pressures is the
 * chord-weighted Laplacian of the linearised identity; a major arc, a lens's outer film, keeps
 * its bulge; a cell's films to itself are left out). Junction positions, targets and the
 * topology are never touched. Kept (true) when Newton converged and the arcs bring the
 * junctions more than twice as close to 120 degrees on average (Measure's meanAngleError), else the state is left as it
 * was (false). From a straightened equilibrium, whose junctions are the equilibrium's, the
 * result is the equilibrium itself (measured: mean angle errors of 12-15 degrees to 1e-9,
 * pressures to 1e-11 of their spread). Raw Poisson-Voronoi and Lloyd-relaxed networks are left
 * alone (tested): the arcs do not halve their angle errors (with the linearised step, 24-25 ->
 * 20-21 and 11 -> 8 degrees), and on raw starts neither the arcs nor the pressures alone were a
 * gain (measured: fewer iterations on some seeds, more on others).
 */
bool EstimateStartPressures(Mesh& mesh, double gamma);

/**
 * The junctions in colour classes: no two junctions of one class lie on the same real cell, so
 * their Gauss-Seidel blocks share no unknown and read none of each other's (the paper's future
 * work: a red-black, here graph-coloured, parallel Gauss-Seidel). Greedy, in index order.
 */
std::vector<std::vector<Index>> ColourJunctions(const Mesh& mesh);

/** The paper's blocked nonlinear Gauss-Seidel with numerical block Jacobians (see above); with
 *  GaussSeidelOptions::coloured, colour by colour with the blocks of a colour in parallel. */
EquilibriumReport RelaxGaussSeidel(Mesh& mesh, const GaussSeidelOptions& options);

/**
 * The turning identity of FOAM-PHYSICS.md for cell f: sum_j (p_f - p_j) s_fj - 2 gamma (2 pi -
 * n pi / 3), with s_fj the arc lengths; zero at an exact equilibrium.
 */
double TurningResidual(const Mesh& mesh, Index f, double gamma);

} // namespace foam

#endif
