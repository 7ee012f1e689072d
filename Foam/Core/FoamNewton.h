/**
 * @file FoamNewton.h
 * @brief Global Newton equilibrium solvers on all unknowns at once, with T1 flips.
 *
 * Two systems (FoamEquations.h), one loop:
 *  - SaddlePoint (the default): Newton on the Lagrangian of film length at fixed cell areas.
 *    Each iteration solves the symmetric saddle-point (KKT) system
 *        [ H + delta D   B^T ] [ dy ]   [ -g ]
 *        [ B             0   ] [ w  ] = [ -c ]
 *    over the positions and bulges y and the cell multipliers (H the Lagrangian's Hessian, B the
 *    area constraints' Jacobian, g the Lagrangian's gradient, c the relative area errors), by a
 *    sparse LDL^T factorization (FoamLinearSolver.h; MUMPS by default) whose pattern is that of
 *    the mesh itself: nothing is squared. Its inertia tells a stable foam from a saddle: the
 *    matrix must have exactly one negative eigenvalue per constraint; otherwise H is shifted by
 *    delta times its diagonal (delta grown until the inertia is right, inertia correction as in
 *    IPOPT), so that every step is a descent direction of the merit function
 *    E / gamma + nu * sum |c|. A step is cut back until it lowers the merit (Armijo) or halves the
 *    residual of the equations, keeps every bulge inside (-pi, pi) and every simple cell simple;
 *    from a state that meets the areas, a full step refused for the area errors it raised gets a
 *    second-order correction first (one more solve restoring the areas, Nocedal & Wright 18.3).
 *    The rigid motions (and, on a torus, the pressure gauge: one cell's area constraint is left
 *    out, it follows from the others) are taken care of by delta and the reference cell.
 *  - LevenbergMarquardt (the reference): the residual rows (areas, angles, Laplace) with the
 *    damped normal equations (J^T J + lambda D) dz = -J^T r, Cholesky (CHOLMOD), lambda adapting
 *    to whether the residual fell.
 * T1 flips follow FoamT1Policy.h (batch by default for the saddle point, each iteration for
 * Levenberg-Marquardt); the saddle point's due films in a converged network flip in chunks of
 * at most 16, each followed by a relaxation of the cells around it with the rest held
 * (FoamT1Policy.h, RelaxPatchParts: each connected part on its own; a part where a film
 * collapses stops there, and that film flips in the next chunk). A junction on which no step
 * can be made is repaired by flipping its shortest film that may flip, or by straightening its
 * films, up to 20 times. A saddle-point
 * solve that fails (not at a time or memory limit) from a start whose areas are far from their
 * targets (a cell more than 10% off) is repeated from its start in stages of the targets, on the
 * geometric path from the start's own areas to the targets (continuation; four stages, a stage
 * that fails made again in half the step, down to 1/32; the report's `stages`); if that fails
 * too, or the start was near its targets, it is repeated from its start with
 * Levenberg-Marquardt, whose globalization (the residual norm) is the more forgiving one far from
 * equilibrium; the report says so (fallback).
 */
#ifndef FoamNewton_h
#define FoamNewton_h

#include "FoamEquilibrium.h"
#include "FoamLinearSolver.h"
#include "FoamT1Policy.h"

#include <Eigen/SparseCore>

#include <string>

namespace foam
{

enum class NewtonMethod
{
  SaddlePoint,       ///< Newton on the KKT system of the Lagrangian (the default)
  LevenbergMarquardt ///< damped normal equations of the residual rows (the reference)
};

const char* NewtonMethodName(NewtonMethod m);
/** Parses "saddle-point" or "levenberg-marquardt"; false otherwise. */
bool ParseNewtonMethod(const std::string& text, NewtonMethod& out);

struct NewtonOptions : SolveOptions
{
  NewtonMethod method = NewtonMethod::SaddlePoint;
  int maxIterations = 100;
  T1Options t1; ///< t1.distance = 0: no flips
  /** The linear solver (Auto: MUMPS for the saddle point, CHOLMOD for Levenberg-Marquardt). */
  LinearBackend linearSolver = LinearBackend::Auto;
  /** Largest memory of a factorization, in bytes, as its symbolic analysis predicts it (0: no
   *  limit); a larger system fails at once with the predicted size instead of exhausting the
   *  memory. */
  double maxFactorBytes = 0.0;
  /** Largest cost of one factorization in floating-point operations, as the analysis predicts
   *  it (0: no limit); the saddle point's fallback sets it so that a network whose normal
   *  equations are dense (a cell of very many sides) fails at once instead of running for hours. */
  double maxFactorFlops = 0.0;
  /** Levenberg-Marquardt: the Jacobian in closed form (false: central differences). */
  bool closedFormJacobian = true;
  /** Saddle point: when it fails (not at a limit), solve again from the start in stages of the
   *  targets, then with Levenberg-Marquardt (EquilibriumReport::fallback says so); false:
   *  neither. */
  bool fallback = true;
  /** With fallback: false leaves out the last of the two, Levenberg-Marquardt (a coarsening
   *  step tries shorter steps first; CoarseningStep). */
  bool levenbergMarquardtFallback = true;
  /** Saddle point: near an equilibrium, a step may reuse the last factorization as GMRES's
   *  preconditioner instead of making its own (a chord step; FoamSaddlePointSystem.cxx);
   *  false: every step factorizes (the reference). */
  bool chordSteps = true;
  /** With chordSteps: after a batch of flips that keeps the number of unknowns (no cell
   *  removed), the factorization from before the flips may serve the chord steps, corrected
   *  exactly on the unknowns the flips changed (FoamSaddlePointSystem.cxx, ChangedRings); false:
   *  the first step after flips factorizes. */
  bool chordAcrossFlips = true;
  /** Saddle point: a step cut short because a few cells (at most 1 % of them) tangled at its
   *  full length grows the shift around those cells only, and the rest keep the shift they had
   *  (FoamSaddlePointSystem.cxx, RegionDelta); false: the whole shift grows fourfold, as after
   *  any step cut short (the reference). */
  bool regionalShift = true;
  /** Saddle point: far from an equilibrium (the residual above 1 % of the largest since the
   *  topology changed), a factorization with more negative eigenvalues than a stable foam's
   *  still gives the step if that step curves upwards along itself, dy^T (H + delta D) dy >=
   *  0.01 sum |H_ii| dy_i^2 (Chiang & Zavala's inertia-free test), and the line search decides.
   *  Not a step that cuts the residual more than tenfold (it nears a stationary point, which
   *  may be a saddle), no chord step after such a step, and not closer to the equilibrium:
   *  there the inertia must be right, so that the solve ends at a minimum. False (the default): a wrong inertia always grows the
   *  shift. Measured (README, "Steps at a wrong inertia"): a raw 10^6-cell torus reached a
   *  residual of 188 in 2,347 s, against 409 at 2,360 s without; on raw 10^3-10^5-cell starts
   *  between 5 % faster and 14 % slower, and 1,000-cell coarsening runs 8 % slower. */
  bool inertiaFreeSteps = false;
  /** Saddle point: after a step that leaves the residual concentrated on a few places (1 % of
   *  the equations carrying 95 % of its square), the cells there are relaxed first with the
   *  rest held (a residual patch, RelaxPatchParts, with two rings around them), and kept if
   *  that halves the whole residual, or if a film collapsed in it (that film then flips at once,
   *  with a patch around it); a patch refused at cells that loop at every trial has them
   *  repaired (by films that have not flipped in the solve). False: never (the reference). */
  bool residualPatches = true;
  /** Saddle point: a start whose real cells all have the same pressure gets its pressures and
   *  arcs from EstimateStartPressures (FoamEquilibrium.h) first, where they fit. */
  bool startEstimate = true;
  /** A fresh options object with the T1 schedule each method is meant for. */
  static NewtonOptions For(NewtonMethod method);
};

/** Iterates until the tolerances hold or maxIterations; report.sweeps = iterations. */
EquilibriumReport RelaxNewton(Mesh& mesh, const NewtonOptions& options);

/** Levenberg-Marquardt's Jacobian in closed form and by central differences (for tests). */
void NewtonJacobians(Mesh& mesh, double gamma, Eigen::SparseMatrix<double>& analytic,
  Eigen::SparseMatrix<double>& differences);

/** The saddle-point system at the current state, for tests and diagnostics. */
struct SaddlePointInertia
{
  int unknowns = 0;     ///< positions and bulges
  int constraints = 0;  ///< cells with an area constraint
  int negative = 0;     ///< negative eigenvalues of the KKT matrix (with a tiny shift of H)
  /** negative == constraints: the Hessian is positive on every motion that keeps the areas
   *  (apart from the rigid ones): a stable equilibrium, or a state Newton steps downhill from. */
  bool Stable() const { return this->negative == this->constraints; }
};
SaddlePointInertia InertiaOf(const Mesh& mesh, double gamma);

/**
 * For tests: the change of every face's pressure in one saddle-point step from the current state
 * with H shifted by delta (times its diagonal), as Newton's iteration makes it (above a shift of
 * 10 the multipliers come from the gradient alone). False if the system could not be factorized.
 */
bool SaddlePointStepPressures(const Mesh& mesh, double gamma, double delta, std::vector<double>& change);

/**
 * The saddle-point system's pieces at the current state, dense, for tests: the Lagrangian's
 * gradient g (positions then bulges), the lower triangle of K (without shift), the constraint
 * residuals c, and the Lagrangian's value L / gamma.
 */
void SaddlePointPieces(const Mesh& mesh, double gamma, Eigen::VectorXd& gradient,
  Eigen::SparseMatrix<double>& lowerK, Eigen::VectorXd& constraints, double& lagrangian);

} // namespace foam

#endif
