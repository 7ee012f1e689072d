// The saddle-point (KKT) Newton system of FoamNewton.h.
#include "FoamNewtonSystem.h"

#include "FoamEquations.h"
#include "FoamGeometry.h"
#include "FoamText.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace foam
{

namespace
{
/** The smallest shift of H (times its diagonal): it makes the rigid motions, which leave every
 *  equation unchanged, definite without changing any other step measurably. */
constexpr double DeltaMin = 1e-10;
/** The first shift when the inertia is wrong and no shift was needed before (IPOPT's delta_0),
 *  the factor by which it grows while the inertia is wrong or no trial is taken, and the
 *  largest. (After a step it falls by the step's own measure: see Iterate.) */
constexpr double DeltaFirst = 1e-4;
constexpr double DeltaGrow = 8.0;
constexpr double DeltaMax = 1e12;
/** The constraint block's diagonal: -this. Tiny, so that the matrix is quasi-definite for the
 *  back-ends without pivoting once H is shifted. */
constexpr double ConstraintShift = 1e-14;
/** Armijo's sufficient decrease, and the penalty rule's rho (Nocedal & Wright, eq. 18.36). */
constexpr double Armijo = 1e-4;
constexpr double PenaltyRho = 0.1;
constexpr double PenaltyCap = 1e3;
/** Chord steps (FoamNewton.h): after a full Newton step that left at most ChordRatio of the
 *  residual, at a shift of at most ChordShift, the next step reuses its factorization while each
 *  such step leaves at most ChordRatio of the residual again. Such a step solves the current
 *  Newton system by GMRES, preconditioned by the last (shifted) factorization, to a forcing
 *  between ChordForcingMin and ChordForcing of the residual in at most ChordKrylov iterations.
 *  The last factorization alone left the modes softer than the shift unsolved (measured on the
 *  warm 10,000-cell frame after its flip, at the shift 1e-4: ratios 0.05, 0.09, 0.27, then a
 *  new factorization; with GMRES 3-5 iterations a step and ratios of 1e-3 to 4e-3), so chord
 *  steps followed only steps of shift 1e-6 or less before. GMRES resolves those modes about one
 *  per iteration, and a network of n unknowns has about n times the shift of them (its softest
 *  modes are about 1/n as stiff as its films), so the shift may be up to ChordModes / n, within
 *  [ChordShiftMin, ChordShiftMax]. Measured: 30 Figure-6 steps 646 / 608 -> 596 / 578
 *  factorizations and the warm 10,000-cell frame 3 -> 2 with 1e-4 (1e-3: 588 for seed 1, 1e-2:
 *  624); the warm tiled 100,000-cell frame (800,000 unknowns) with 1e-4 took GMRES 8 iterations
 *  a step without reaching the forcing, 15.9 -> 19.2 s, where 1e-6 leaves it as it was. */
constexpr double ChordShiftMin = 1e-6;
constexpr double ChordShiftMax = 1e-4;
constexpr double ChordModes = 10.0;
double ChordShift(int unknowns)
{
  return std::clamp(ChordModes / std::max(unknowns, 1), ChordShiftMin, ChordShiftMax);
}
constexpr double ChordRatio = 0.1;
/** A forcing of 1e-3 throughout was as good on the warm free frame and 10 % slower on the
 *  periodic one (its MUMPS solves cost 22 ms); down to 1e-6, GMRES on the free one ran its 8
 *  iterations without reaching it (the rotation showed: a Ritz value of 0.037). */
constexpr double ChordForcing = 1e-3;
constexpr double ChordForcingMin = 1e-4;
/** An iterative back-end (LinearSolver::Iterative) solves each Newton system to a relative
 *  residual between these (Eisenstat-Walker). Measured on the raw 1,000-cell free start of seed
 *  3: at most 1e-1, 1e-2, 1e-4 took 25, 18, 19 iterations and 2.5, 2.3, 3.7 s; a floor of 1e-10
 *  left the warm 10,000-cell frame stalled where GMRES could not reach it at small shifts. */
constexpr double IterativeForcing = 1e-2;
constexpr double IterativeForcingMin = 1e-6;
constexpr int ChordKrylov = 8;
/** Chord steps across flips (NewtonOptions::chordAcrossFlips): a flip keeps every unknown's
 *  index, so a factorization made before a batch of flips (after a step a chord step could
 *  have followed) still has the system's size. Alone it preconditions the system after the
 *  flips badly (the warm 10,000-cell frame after its one flip: GMRES 12-14 iterations a step,
 *  smallest Ritz values 0.1). So each preconditioning solve is followed by an exact solve on
 *  the unknowns whose rows the flips changed and ChangedRings rings of unknowns around them
 *  (K's graph), with K's entries there shifted as that factorization was (a multiplicative
 *  two-level correction): 4-6 iterations a step, Ritz values 0.56-0.96 (1 ring: 5-6, 3 rings
 *  and 5: 4-6). The analysis of the new pattern waits until a step factorizes. Measured (one
 *  core, the old way beside): the warm 10,000-cell frame 2 -> 1 factorizations, 0.53 -> 0.42 s;
 *  30 Figure-6 steps of seed 2 578 -> 549 factorizations; 10 periodic diffusion steps 182 ->
 *  177; the first three 10^5-cell steps 13 / 30 / 14 -> 11 / 28 / 14. */
constexpr int ChangedRings = 2;
/* When the first chord step after a batch of flips is refused (its GMRES did not reach the ratio,
 * or showed a lost inertia), no later batch of the solve tries again: on the tiled 10^5- and
 * 10^6-cell frames, whose first steps factorize at the smallest shift, the corrected
 * factorization showed Ritz values of -285 and -293 after the first batch (3 GMRES iterations
 * of 0.35 and 3.2 s each, wasted), where on the warm 10,000-cell frames (shifts 1e-10 and 1e-4)
 * and in coarsening steps (2.6e-6 to 1e-4) it served with 0.56-0.97. */
/** A chord step is refused if a Ritz value of the preconditioned Newton matrix has a real part
 *  below minus this (see KrylovResult): the matrix has lost the inertia of a stable foam that
 *  the factorization had, and the step might make for a saddle. A mode softer than the shift
 *  has a Ritz value between 0 and 1 (lambda / (lambda + delta d)); the rigid motions, which
 *  change no equation, one near 0 of either sign (a free cluster's rotation: K r is of the
 *  order of the residual). Measured on the warm 10,000-cell frames: 0.57 and above, and 0.037
 *  when GMRES went deep enough for the rotation. */
constexpr double ChordRitz = 0.01;
/** Above this shift a step's multipliers come from the gradient alone (SplitMultipliers): with
 *  H stiffened to H + delta D, the step still restores the areas (B dy = -c), and the part of
 *  the multipliers' change that does so grows like delta times the area errors,
 *  delta (B D^-1 B^T)^-1 c: no estimate of the pressures. Kept, it made them explode on raw
 *  starts (10,000 cells: residuals of 9e7 at shifts of 26-105; 100,000 cells: 1.5e6 and no
 *  recovery). Measured on raw 10,000-cell starts, seeds 1-3 (iterations): free 95 / 70 / 60 ->
 *  71 / 63 / 64, periodic 80 / 86 / 78 -> 80 / 86 / 67; with 1 instead of 10, free 82 / 64 / 77. */
constexpr double MultiplierSplitShift = 10.0;
/** The second-order correction of a full step is tried from states whose mean relative area
 *  error is at most this: the settled networks whose due films flip (T1Options::settledArea,
 *  the same 1e-2). Only from states that met the area tolerance before, the first step after a
 *  batch in a settled network met the Maratos effect (cut to a quarter) and the batches there
 *  saved nothing (30 Figure-6 steps 739 -> 750 factorizations; with this 646). */
constexpr double SecondOrderAreaError = 1e-2;
/** A step that leaves more than this fraction of the residual counts as stalled. */
constexpr double StalledRatio = 0.9;
/** A step may not leave a cell less than this fraction of its target area. */
constexpr double MinimumAreaFraction = 1e-3;
/** A trial step is cut back locally around tangling cells this many times before globally. */
constexpr int LocalHalvings = 4;
/** Trial steps of one factorization: 1, 1/2, 1/4 (then the shift grows). */
constexpr int LineSearchSteps = 3;
/** Where at most this share of the cells tangled the full step of an accepted (shorter) step,
 *  the shift grows around them only (RegionDelta), not everywhere. */
constexpr double RegionShare = 1e-2;
/** A regional shift falls by this factor at each accepted step. */
constexpr double RegionDecay = 0.5;
/** A factorization with more negative eigenvalues than a stable foam's still serves where the
 *  step's curvature dy^T (H + delta D) dy is at least this times sum |H_ii| dy_i^2
 *  (NewtonOptions::inertiaFreeSteps) ... */
constexpr double InertiaFreeCurvature = 1e-2;
/** Where the back-end cannot tell the inertia (an iterative one), the step is taken where its
 *  curvature is at least this times the same sum: positive beyond rounding. 1e-2 there cost
 *  the warm 1,000-cell frame 75-135 iterations instead of 4 (the steps along its soft modes
 *  curve upwards only slightly); 1e-4 and 1e-8 took the same 4. */
constexpr double UnknownInertiaCurvature = 1e-8;
/** ... while the residual is above this share of the largest since the topology was last
 *  built: the last steps to an equilibrium keep the inertia test, and so end at a minimum. */
constexpr double InertiaFreeResidual = 1e-2;
/** ... and an inertia-free step that lowers the residual below this share of its start is
 *  not taken (it is near a stationary point, perhaps a saddle). */
constexpr double InertiaFreeRatio = 0.1;
/** The shift from which the same cells looping at the last trial of two shifts in a row refuse
 *  the iteration (see Iterate): below it, larger shifts still untangle them. */
constexpr double SameCellsShift = 1.0;

/** With the trace: the seconds of the linear solver's calls, printed when a system ends. */
struct LinearTimes
{
  double analyse = 0.0, factorize = 0.0, solve = 0.0;
  int solves = 0;
};
template <typename F>
auto Timed(double& total, F&& f)
{
  const auto t0 = std::chrono::steady_clock::now();
  auto result = f();
  total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

/**
 * Unknowns: junction v's x and y at 2v, 2v + 1; film e's bulge at 2 V + e (y, ny in all); then
 * one multiplier per constrained cell (the real cells but, on a torus, the reference cell, whose
 * constraint follows from the others). Multipliers: mu_f = A*_f lambda_f with lambda_f =
 * (p_f - p_ref) / gamma; the pressures are the stored state, lambda is read from them.
 */
class SaddlePointSystem final : public NewtonSystem
{
public:
  /** With `patch` (per face, 1 inside), only the junctions whose three faces are inside and the
   *  films between two faces inside move (the ghost counts as inside); the rest is held. */
  SaddlePointSystem(Mesh& m, const NewtonOptions& o, LinearSolver& s,
    const std::vector<char>* patch = nullptr)
    : M(m)
    , O(o)
    , Solver(s)
    , IsPatch(patch != nullptr)
  {
    for (const Cell& c : m.cells)
    {
      this->StartMeanPressure += c.pressure / m.NumberOfFaces();
    }
    if (patch)
    {
      this->InPatch = *patch;
      this->FixedReference = this->ReferencePressure();
    }
    if (!patch && !m.IsPeriodic())
    {
      // A free cluster's rotation is a zero mode only at equilibrium; away from it (a coarsening
      // step's start) its curvature is often slightly negative, and the smallest shift fails the
      // inertia test: start at DeltaFirst, as after flips (measured: the first 60 Figure-6 steps
      // 1,434 -> 1,374 factorizations, the same iterations, events and energies; the raw
      // 10,000-cell free start 118 -> 117). A torus has no rotation: unchanged there.
      this->AfterFlips = true;
    }
  }

  ~SaddlePointSystem() override
  {
    if (TraceNewton())
    {
      // The linear solver's share of the solve: analyses, factorizations (and the factor's
      // predicted operations and bytes), solves.
      std::fprintf(stderr,
        "newton %s n=%d: %d analyses %.3f s, %d factorizations %.3f s (%.3g flops, %.3g bytes), "
        "%d solves %.3f s%s\n",
        this->IsPatch ? "patch" : "whole", this->N, this->Analyses, this->Times.analyse,
        this->Factorizations, this->Times.factorize, this->Solver.PredictedFlops(),
        this->Solver.PredictedBytes(), this->Times.solves, this->Times.solve,
        this->Solver.Iterative()
          ? Cat(" (", this->Solver.KrylovIterations(), " Krylov iterations)").c_str()
          : "");
    }
  }
  SaddlePointSystem(const SaddlePointSystem&) = delete;
  SaddlePointSystem& operator=(const SaddlePointSystem&) = delete;

  bool Rebuild(IterationResult& out) override;
  /** The solver's analysis of K's pattern. */
  bool AnalyseNow(IterationResult& out);
  /** Changed = the unknowns whose rows differ between the factorization's pattern and K's,
   *  and ChangedRings rings; the patterns of ChangedRows and ChangedBlock, and the block's
   *  analysis. */
  void MarkChanged();
  /** K's current values into ChangedRows and ChangedBlock (shifted as the solver's
   *  factorization was), and the block factorized. */
  bool FactorizeChanged();
  IterationResult Iterate() override;
  std::string Worst() const override;
  void Finish() override;
  void Flipped() override { this->AfterFlips = true; }
  /** The shift was raised for what the patch relaxed: the next step starts at DeltaFirst at
   *  most (measured: 10 periodic 10^4-cell diffusion steps 139 -> 131 factorizations). */
  void Relaxed() override { this->LastDelta = std::min(this->LastDelta, DeltaFirst); }
  std::vector<Index> HotCells(double share, double fraction) const override;
  /** Assembles the residual (not K) at the current state. */
  double Residual() override
  {
    this->Assemble(false);
    return this->ResidualNorm();
  }
  double AssembledResidual() const override { return this->ResidualNorm(); }

  /** Assembles K (if `matrix`), the gradient and the constraint residuals at the current state. */
  void Assemble(bool matrix);
  /** Sets H's shift delta (times its diagonal) and factorizes. */
  LinearStatus FactorizeShifted(double delta);
  /** out = B dy (the constraint rows of K times the primal part of a step). */
  void ConstraintProduct(const Eigen::VectorXd& dy, Eigen::VectorXd& out) const;
  int Constraints() const { return this->N - this->Ny; }
  int PrimalUnknowns() const { return this->Ny; }
  /** The junctions that move (all, or a patch's). */
  const std::vector<Index>& MovingJunctions() const { return this->Junctions; }
  double Lambda(Index f) const
  {
    if (this->IsPatch)
    {
      // Every face's multiplier enters (those held too), relative to the pressure of the start.
      return (this->M.cells[f].pressure - this->FixedReference) / this->O.gamma;
    }
    return this->Row[f] < 0 ? 0.0 : (this->M.cells[f].pressure - this->ReferencePressure()) / this->O.gamma;
  }
  double ReferencePressure() const
  {
    return this->M.IsPeriodic() ? this->M.cells[this->M.NumberOfFaces() - 1].pressure
                                : this->M.cells[this->M.ghost].pressure;
  }
  /** For tests: the step at the last factorization (shift delta) with SplitMultipliers' rule. */
  bool SolveAndSplit(double delta, const Eigen::VectorXd& gradient)
  {
    this->Saved.Save(this->M);
    return this->SolveStep() && this->SplitMultipliers(delta, gradient);
  }
  /** For tests: the state moved by the whole step. */
  void SetFullStep()
  {
    this->Local.clear();
    this->SetTrial(1.0);
  }
  /** Patch: whether the moving junctions meet the angles, and the constrained cells their areas,
   *  to a tenth of the tolerances. */
  bool Converged() const;
  const SymmetricMatrix& Matrix() const { return this->K; }
  const Eigen::VectorXd& Gradient() const { return this->G; }
  const Eigen::VectorXd& ConstraintResiduals() const { return this->C; }
  double LagrangianValue() const;

private:
  /** The column of junction i's x (kind 0) or y (1), or film i's bulge (2); -1 if held. */
  int Column(int kind, Index i) const
  {
    if (kind == 2)
    {
      return this->FilmColumn[i];
    }
    return this->JunctionColumn[i] < 0 ? -1 : this->JunctionColumn[i] + kind;
  }
  /** The columns of film e's five unknowns (its junctions' x and y, its bulge), -1 if held. */
  void FilmColumns(Index e, int idx[5]) const
  {
    const Index a = this->M.Origin(2 * e), b = this->M.Dest(2 * e);
    idx[0] = this->Column(0, a);
    idx[1] = this->Column(1, a);
    idx[2] = this->Column(0, b);
    idx[3] = this->Column(1, b);
    idx[4] = this->FilmColumn[e];
  }
  /** SimpleCells and StepBreaksCells over the system's faces and films. */
  void MarkSimple();
  bool Breaks() const;
  /** Cell f was a simple loop at the start of the iteration and the trial makes it loop. */
  bool Loops(Index f) const
  {
    return this->Simple[f] && !(std::abs(CellTurning(this->M, f) - 2.0 * Pi) < Pi);
  }
  /** The numbering of the unknowns: all of them, or a patch's. */
  void Number();
  double Energy() const; ///< 2 * total film length (E / gamma)
  double AbsoluteConstraints() const;
  double ResidualNorm() const { return std::sqrt(this->G.squaredNorm() + this->C.squaredNorm()); }
  void SetTrial(double alpha);
  /** Films longer than T_dist (or 1e-3 if none) whose chord the trial step turns by more than a
   *  right angle (a fold the turning test can miss); with `mark`, their cells are marked. */
  bool ReversedFilms(bool all, std::vector<char>* mark = nullptr) const;
  /** A step with the last factorization (see Iterate); false if it was not taken. */
  bool ChordStep(IterationResult& out);
  /** With the step solved at shift delta: above MultiplierSplitShift, its multipliers are
   *  replaced by those of the right-hand side (-g, 0) (one more solve; the primal part stays).
   *  As delta grows they tend to the D-weighted least-squares change, -(B D^-1 B^T)^-1 B D^-1 g,
   *  whatever delta is. False if that solve failed (the step is left as it was). */
  bool SplitMultipliers(double delta, const Eigen::VectorXd& gradient)
  {
    if (!(delta > MultiplierSplitShift))
    {
      return true;
    }
    Eigen::VectorXd part(this->N);
    part.head(this->Ny) = -gradient;
    part.tail(this->N - this->Ny).setZero();
    if (!this->TimedSolve(part))
    {
      return false;
    }
    this->Step.tail(this->N - this->Ny) = part.tail(this->N - this->Ny);
    return true;
  }
  /** Step = the solution of the Newton system at the current state (K as assembled, without
   *  the shift) for (-g, -c), by GMRES with the current factorization (see ChordKrylov). False
   *  if it failed, did not reach ChordRatio, or K has lost the inertia (ChordRitz). */
  bool KrylovStep()
  {
    Eigen::VectorXd b(this->N);
    b.head(this->Ny) = -this->G;
    b.tail(this->N - this->Ny) = -this->C;
    // Eisenstat and Walker's second forcing term (SIAM J. Sci. Comput. 17, 1996), 0.9 times the
    // square of the last step's ratio: the linear solve as accurate as the quadratic
    // convergence can use, between ChordForcingMin and ChordForcing.
    const double forcing =
      std::clamp(0.9 * this->LastRatio * this->LastRatio, ChordForcingMin, ChordForcing);
    if (this->Stale && !(this->ChangedAnalysed && this->FactorizeChanged()))
    {
      return false;
    }
    auto corrected = [&](Eigen::VectorXd& r) {
      // The factorization of the system before the flips, then the changed unknowns' residual
      // solved exactly on them (a multiplicative two-level correction).
      Eigen::VectorXd z = r;
      if (!this->Solver.Precondition(z))
      {
        return false;
      }
      Eigen::VectorXd t(this->Changed.size());
      for (std::size_t i = 0; i < this->Changed.size(); ++i)
      {
        t[i] = r[this->Changed[i]];
      }
      t -= this->ChangedRows * z;
      if (!this->ChangedSolver->Solve(t))
      {
        return false;
      }
      for (std::size_t i = 0; i < this->Changed.size(); ++i)
      {
        z[this->Changed[i]] += t[i];
      }
      r = z;
      return true;
    };
    const KrylovResult k = Timed(this->Times.solve, [&]() {
      if (this->Stale)
      {
        return PreconditionedGmres(
          this->K, corrected, b, this->Step, forcing, ChordKrylov, -ChordRitz);
      }
      return PreconditionedGmres(this->K, this->Solver, b, this->Step, forcing, ChordKrylov);
    });
    this->Times.solves += k.iterations;
    if (TraceNewton())
    {
      std::fprintf(stderr, "chord %s n=%d r0=%.3g: gmres %d residual %.3g ritz %.3g%s\n",
        this->IsPatch ? "patch" : "whole", this->N, b.norm(), k.iterations, k.residual,
        k.smallestRitz, this->Stale ? Cat(" stale ", this->Changed.size()).c_str() : "");
    }
    return k.solved && k.residual <= ChordRatio && k.smallestRitz >= -ChordRitz;
  }
  /** Step = the solution for the right-hand side (-g, -c) with the current factorization. */
  bool SolveStep()
  {
    this->Step.resize(this->N);
    this->Step.head(this->Ny) = -this->G;
    this->Step.tail(this->N - this->Ny) = -this->C;
    return this->TimedSolve(this->Step);
  }
  /** A solve with the current factorization, counted and timed for the trace. */
  bool TimedSolve(Eigen::VectorXd& x)
  {
    ++this->Times.solves;
    return Timed(this->Times.solve, [&]() { return this->Solver.Solve(x); });
  }

  Mesh& M;
  const NewtonOptions& O;
  LinearSolver& Solver;
  int Nv = 0, Ne = 0, Ny = 0, N = 0;
  Index Reference = None;
  bool IsPatch = false;
  bool AfterFlips = false;
  std::vector<char> InPatch;  ///< patch: per face
  double FixedReference = 0.0; ///< patch: the reference pressure at its start
  std::vector<int> Row; ///< per face: its multiplier's row, or -1
  std::vector<int> JunctionColumn, FilmColumn; ///< per junction (x; y next) and film, or -1
  std::vector<Index> Junctions, Films; ///< the moving ones, in column order
  std::vector<Index> Faces; ///< the real faces whose areas the system sees (held or constrained)
  SymmetricMatrix K;
  std::vector<int> FilmSlot;      ///< 15 per film
  std::vector<int> CellSlot;      ///< the entries of CellAreaGradient, cell after cell
  std::vector<int> CellSlotStart; ///< per face
  std::vector<int> DiagonalSlot;  ///< per unknown
  std::vector<double> Diagonal;   ///< H's diagonal before the shift
  Eigen::VectorXd Bdy;
  Eigen::VectorXd G, EnergyGradient, C, Step;
  double Nu = 0.0;        ///< penalty of the merit function
  double PenaltyFloor = 0.0; ///< 2 x the mean perimeter of the cells at the start of the solve
  double LastDelta = 0.0; ///< the last shift that gave the right inertia (0: DeltaMin was enough)
  bool ChordReady = false; ///< the last factorization may serve the next step (see Iterate)
  bool HaveFactor = false; ///< the solver holds a factorization of a system of N unknowns
  bool AnalysisPending = false; ///< K's pattern changed since the solver's analysis
  bool Stale = false; ///< the factorization is of K's pattern before flips (see Rebuild)
  bool StaleRefused = false; ///< a first chord step across flips was refused in this solve
  /** The largest residual at an iteration's start since the last Rebuild (the inertia-free
   *  test's reference). */
  double LargestResidual = 0.0;
  int StaleTaken = 0; ///< chord steps across the last batch of flips
  double FactorDelta = 0.0; ///< the shift of the solver's factorization
  /** The pattern of the solver's factorization (when Stale; its values are not kept). */
  std::vector<int> BeforeOuter, BeforeInner;
  std::vector<int> Changed; ///< Stale: the unknowns near the rows the flips changed, ascending
  Eigen::SparseMatrix<double, Eigen::RowMajor> ChangedRows; ///< K's rows of Changed
  SymmetricMatrix ChangedBlock; ///< K on Changed (lower triangle), shifted
  std::vector<int> ChangedRowSlot, ChangedBlockSlot; ///< where their values are in K (see MarkChanged)
  std::unique_ptr<LinearSolver> ChangedSolver; ///< factorization of ChangedBlock
  bool ChangedAnalysed = false;
  double LastRatio = 1.0;  ///< the residual the last accepted step left, over the one before
  double PreviousResidual = 0.0; ///< residual0 of the last Iterate (0: none yet)
  double Forcing = IterativeForcing; ///< an iterative back-end's last relative tolerance
  double StartMeanPressure = 0.0;
  int LastN = 0; ///< the size of the last analysed system
  StateCopy Saved;
  std::vector<char> Simple;
  std::vector<double> Local; ///< per junction: the share of the step it takes (empty: all of it)
  /** Per junction: a shift of its own, raised around the cells that tangled the full step of
   *  an accepted step (see Iterate); its columns and its films' take the larger of it and the
   *  global shift. Empty: none. Kept across T1 flips (they keep the junctions' numbers). */
  std::vector<double> RegionDelta;
  bool FactorRegional = false; ///< the solver's factorization had a regional shift
  /** Raises the regional shift around `cells` (their junctions and their neighbours' next to
   *  them) one step of the global schedule above max(delta, its own). False where that would
   *  pass DeltaMax. */
  bool RaiseRegion(const std::vector<Index>& cells, double delta);
  /** Calls visit(v) for cell f's junctions and, through the film leaving each, the third
   *  cell's junction there (its neighbours' junctions next to it; some twice): the junctions
   *  a local cut of the step or a regional shift reaches around f. */
  template <class Visit>
  void VisitNearJunctions(Index f, Visit&& visit) const
  {
    const Mesh& m = this->M;
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    do
    {
      visit(m.Origin(h));
      visit(m.Dest(m.NextAround(h)));
      h = m.Next(h);
    } while (h != start);
  }
  LinearTimes Times; ///< with the trace
};

void SaddlePointSystem::Number()
{
  const Mesh& m = this->M;
  this->Nv = m.NumberOfJunctions();
  this->Ne = m.NumberOfFilms();
  const Index nf = m.NumberOfFaces();
  auto inside = [&](Index f) { return !this->IsPatch || m.IsGhost(f) || this->InPatch[f]; };
  this->JunctionColumn.assign(this->Nv, -1);
  this->FilmColumn.assign(this->Ne, -1);
  this->Junctions.clear();
  this->Films.clear();
  this->Faces.clear();
  for (Index v = 0; v < this->Nv; ++v)
  {
    Index h = m.junctions[v].halfEdge;
    bool moves = true;
    for (int k = 0; k < 3; ++k, h = m.NextAround(h))
    {
      moves = moves && inside(m.Face(h));
    }
    if (moves)
    {
      this->JunctionColumn[v] = static_cast<int>(2 * this->Junctions.size());
      this->Junctions.push_back(v);
    }
  }
  int column = static_cast<int>(2 * this->Junctions.size());
  for (Index e = 0; e < this->Ne; ++e)
  {
    if (inside(m.Face(2 * e)) && inside(m.Face(2 * e + 1)))
    {
      this->FilmColumn[e] = column++;
      this->Films.push_back(e);
    }
  }
  this->Ny = column;
  for (Index f = 0; f < nf; ++f)
  {
    if (!m.IsGhost(f) && inside(f))
    {
      this->Faces.push_back(f);
    }
  }
  this->Row.assign(nf, -1);
  // Left out: on a torus the reference cell (its constraint follows from the others); in a
  // patch, one cell of each connected piece whose moving films do not reach the atmosphere (the
  // piece's total area is fixed by its held boundary): the piece's last cell found, its pressure
  // held.
  std::vector<char> dropped(nf, 0);
  if (!this->IsPatch)
  {
    this->Reference = m.IsPeriodic() ? nf - 1 : None;
    if (this->Reference != None)
    {
      dropped[this->Reference] = 1;
    }
  }
  else
  {
    std::vector<char> seen(nf, 0);
    std::vector<Index> queue;
    for (Index f0 : this->Faces)
    {
      if (seen[f0])
      {
        continue;
      }
      seen[f0] = 1;
      queue.assign(1, f0);
      bool open = false;
      for (std::size_t q = 0; q < queue.size(); ++q)
      {
        const Index start = m.cells[queue[q]].halfEdge;
        Index h = start;
        do
        {
          const Index g = m.Face(Mesh::Twin(h));
          if (this->FilmColumn[Mesh::FilmOf(h)] >= 0)
          {
            open = open || m.IsGhost(g);
            if (!m.IsGhost(g) && !seen[g])
            {
              seen[g] = 1;
              queue.push_back(g);
            }
          }
          h = m.Next(h);
        } while (h != start);
      }
      if (!open)
      {
        dropped[queue.back()] = 1;
      }
    }
  }
  int k = this->Ny;
  for (Index f : this->Faces)
  {
    if (!dropped[f])
    {
      this->Row[f] = k++;
    }
  }
  this->N = k;
}

bool SaddlePointSystem::Rebuild(IterationResult& out)
{
  Mesh& m = this->M;
  // The flips came after a step that a chord step could have followed: the factorization may
  // serve after them too (see ChangedRings and below).
  // (Not a factorization with a regional shift: the changed block's diagonal is shifted by the
  // global one, see FactorizeChanged.)
  const bool reuse = this->ChordReady && this->HaveFactor && this->O.chordSteps &&
    this->O.chordAcrossFlips && !this->IsPatch && !this->StaleRefused && !this->FactorRegional;
  this->Number();
  this->LargestResidual = 0.0;
  if (this->RegionDelta.size() != static_cast<std::size_t>(this->Nv))
  {
    this->RegionDelta.clear(); // (T1 flips keep the junctions' numbers, T2 do not)
  }
  if (reuse && !this->Stale && this->N == this->LastN && this->K.cols() == this->N)
  {
    // The pattern of the solver's factorization (K's, before it is built anew below).
    const int* outer = this->K.outerIndexPtr();
    this->BeforeOuter.assign(outer, outer + this->N + 1);
    this->BeforeInner.assign(this->K.innerIndexPtr(), this->K.innerIndexPtr() + outer[this->N]);
  }
  // The old factorization serves after the flips (below), or it goes now: the new pattern and
  // its analysis need not share the memory with it (measured at 10^6 cells: the peak was here,
  // beside the factor's 3.85 GB workspace).
  const bool stale = reuse && this->N == this->LastN &&
    this->BeforeOuter.size() == static_cast<std::size_t>(this->N) + 1;
  if (!stale)
  {
    this->Solver.Release();
    this->HaveFactor = false;
  }
  this->ChordReady = false;
  if (this->PenaltyFloor == 0.0)
  {
    double perimeter = 0.0;
    for (Index f : this->Faces)
    {
      perimeter += CellPerimeter(m, f);
    }
    this->PenaltyFloor = this->Faces.empty() ? 0.0 : 2.0 * perimeter / this->Faces.size();
  }
  // The pattern: every entry the assembly will add, in its order, then the diagonal.
  // Their number at most: 15 per film, 7 per side of a constrained cell (CellAreaGradient), N
  // (a reserve short of it doubled both lists' capacity).
  std::size_t entries = 15 * this->Films.size() + static_cast<std::size_t>(this->N);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    entries += this->Row[f] >= 0 ? 7 * static_cast<std::size_t>(m.Sides(f)) : 0;
  }
  std::vector<int> entryRow, entryColumn;
  entryRow.reserve(entries);
  entryColumn.reserve(entries);
  auto add = [&](int r, int c) {
    entryRow.push_back(std::max(r, c));
    entryColumn.push_back(std::min(r, c));
  };
  // Per film, its 15 entries' places in the entry list (-1: a held unknown's).
  std::vector<int> filmEntry(15 * this->Films.size(), -1);
  for (std::size_t k = 0; k < this->Films.size(); ++k)
  {
    int idx[5];
    this->FilmColumns(this->Films[k], idx);
    for (int i = 0; i < 5; ++i)
    {
      for (int j = 0; j <= i; ++j)
      {
        if (idx[i] >= 0 && idx[j] >= 0)
        {
          filmEntry[15 * k + LowerIndex(i, j)] = static_cast<int>(entryRow.size());
          add(idx[i], idx[j]);
        }
      }
    }
  }
  const std::size_t cellEntries = entryRow.size();
  this->CellSlotStart.assign(m.NumberOfFaces() + 1, 0);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    this->CellSlotStart[f] = static_cast<int>(entryRow.size() - cellEntries);
    if (this->Row[f] >= 0)
    {
      CellAreaGradient(m, f, [&](int kind, Index i, double) {
        const int c = this->Column(kind, i);
        if (c >= 0)
        {
          add(this->Row[f], c);
        }
      });
    }
  }
  this->CellSlotStart[m.NumberOfFaces()] = static_cast<int>(entryRow.size() - cellEntries);
  for (int i = 0; i < this->N; ++i)
  {
    add(i, i);
  }
  // Compressed columns: count, fill, sort each column and merge duplicates.
  std::vector<int> start(this->N + 1, 0);
  for (int c : entryColumn)
  {
    ++start[c + 1];
  }
  for (int c = 0; c < this->N; ++c)
  {
    start[c + 1] += start[c];
  }
  std::vector<int> rows(entryRow.size());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < entryRow.size(); ++p)
    {
      rows[fill[entryColumn[p]]++] = entryRow[p];
    }
  }
  // Merged in place: each column's distinct rows move to the front of the list. Every list goes
  // as soon as it has served, and the old K before the new one is made (the peak of a 10^6-cell
  // solve was here).
  std::vector<int> outer(this->N + 1, 0);
  std::size_t merged = 0;
  for (int c = 0; c < this->N; ++c)
  {
    std::sort(rows.begin() + start[c], rows.begin() + start[c + 1]);
    const auto end = std::unique(rows.begin() + start[c], rows.begin() + start[c + 1]);
    for (auto it = rows.begin() + start[c]; it != end; ++it)
    {
      rows[merged++] = *it; // merged <= its place
    }
    outer[c + 1] = static_cast<int>(merged);
  }
  std::vector<int>().swap(start);
  this->K = SymmetricMatrix();
  this->K.resize(this->N, this->N);
  this->K.resizeNonZeros(static_cast<Eigen::Index>(merged));
  std::copy(outer.begin(), outer.end(), this->K.outerIndexPtr());
  std::copy(rows.begin(), rows.begin() + merged, this->K.innerIndexPtr());
  std::fill(this->K.valuePtr(), this->K.valuePtr() + merged, 0.0);
  std::vector<int>().swap(rows);
  std::vector<int>().swap(outer);
  auto find = [&](int r, int c) {
    const int* o = this->K.outerIndexPtr();
    const int* b = this->K.innerIndexPtr() + o[c];
    const int* e = this->K.innerIndexPtr() + o[c + 1];
    return static_cast<int>(std::lower_bound(b, e, r) - this->K.innerIndexPtr());
  };
  this->FilmSlot.resize(filmEntry.size());
  for (std::size_t p = 0; p < filmEntry.size(); ++p)
  {
    const int q = filmEntry[p];
    this->FilmSlot[p] = q < 0 ? -1 : find(entryRow[q], entryColumn[q]);
  }
  this->CellSlot.resize(entryRow.size() - cellEntries - this->N);
  for (std::size_t p = 0; p < this->CellSlot.size(); ++p)
  {
    this->CellSlot[p] = find(entryRow[cellEntries + p], entryColumn[cellEntries + p]);
  }
  this->DiagonalSlot.resize(this->N);
  for (int i = 0; i < this->N; ++i)
  {
    this->DiagonalSlot[i] = this->K.outerIndexPtr()[i]; // rows ascend from the diagonal
  }
  this->Diagonal.assign(this->N, 0.0);
  for (std::vector<int>* v : { &entryRow, &entryColumn, &filmEntry })
  {
    std::vector<int>().swap(*v);
  }
  if (stale)
  {
    // See ChangedRings: the next step may be a chord step with the last factorization.
    this->AnalysisPending = true;
    this->ChordReady = true;
    this->Stale = true;
    this->StaleTaken = 0;
    this->MarkChanged();
    return true;
  }
  return this->AnalyseNow(out);
}

void SaddlePointSystem::MarkChanged()
{
  std::vector<char> mark(this->N, 0);
  const int* bo = this->BeforeOuter.data();
  const int* bi = this->BeforeInner.data();
  const int* ko = this->K.outerIndexPtr();
  const int* ki = this->K.innerIndexPtr();
  for (int c = 0; c < this->N; ++c)
  {
    int p = bo[c], q = ko[c];
    while (p < bo[c + 1] || q < ko[c + 1])
    {
      if (q == ko[c + 1] || (p < bo[c + 1] && bi[p] < ki[q]))
      {
        mark[bi[p++]] = mark[c] = 1;
      }
      else if (p == bo[c + 1] || ki[q] < bi[p])
      {
        mark[ki[q++]] = mark[c] = 1;
      }
      else
      {
        ++p;
        ++q;
      }
    }
  }
  for (int ring = 0; ring < ChangedRings; ++ring)
  {
    std::vector<char> next = mark;
    for (int c = 0; c < this->N; ++c)
    {
      for (int q = ko[c]; q < ko[c + 1]; ++q)
      {
        if (mark[ki[q]] || mark[c])
        {
          next[ki[q]] = next[c] = 1;
        }
      }
    }
    mark.swap(next);
  }
  this->Changed.clear();
  std::vector<int> position(this->N, -1);
  for (int i = 0; i < this->N; ++i)
  {
    if (mark[i])
    {
      position[i] = static_cast<int>(this->Changed.size());
      this->Changed.push_back(i);
    }
  }
  // The pattern of K's rows of Changed and of K on Changed, each entry's value the slot of K it
  // comes from (exact in a double; a diagonal entry of the block -1 - its unknown, since it is
  // shifted), so that FactorizeChanged only copies values.
  const int n = static_cast<int>(this->Changed.size());
  std::vector<Eigen::Triplet<double>> rows, block;
  for (int c = 0; c < this->N; ++c)
  {
    for (int q = ko[c]; q < ko[c + 1]; ++q)
    {
      const int r = ki[q];
      if (position[r] >= 0)
      {
        rows.emplace_back(position[r], c, q);
      }
      if (position[c] >= 0 && r != c)
      {
        rows.emplace_back(position[c], r, q);
      }
      if (position[r] >= 0 && position[c] >= 0)
      {
        block.emplace_back(position[r], position[c], r == c ? -1 - r : q);
      }
    }
  }
  this->ChangedRows.resize(n, this->N);
  this->ChangedRows.setFromTriplets(rows.begin(), rows.end());
  this->ChangedBlock.resize(n, n);
  this->ChangedBlock.setFromTriplets(block.begin(), block.end());
  auto slots = [](const double* v, Eigen::Index count, std::vector<int>& out) {
    out.resize(static_cast<std::size_t>(count));
    for (Eigen::Index p = 0; p < count; ++p)
    {
      out[p] = static_cast<int>(v[p]);
    }
  };
  slots(this->ChangedRows.valuePtr(), this->ChangedRows.nonZeros(), this->ChangedRowSlot);
  slots(this->ChangedBlock.valuePtr(), this->ChangedBlock.nonZeros(), this->ChangedBlockSlot);
  if (!this->ChangedSolver)
  {
    this->ChangedSolver = MakeLinearSolver(MatrixKind::Indefinite, LinearBackend::Eigen);
  }
  this->ChangedAnalysed = this->ChangedSolver &&
    this->ChangedSolver->Analyse(this->ChangedBlock, 0.0) == LinearStatus::Ok;
}

bool SaddlePointSystem::FactorizeChanged()
{
  // The pattern is MarkChanged's; here K's current values go into it.
  double mean = 0.0;
  for (int i = 0; i < this->Ny; ++i)
  {
    mean += std::abs(this->Diagonal[i]) / std::max(this->Ny, 1);
  }
  const double* kv = this->K.valuePtr();
  double* rows = this->ChangedRows.valuePtr();
  for (std::size_t p = 0; p < this->ChangedRowSlot.size(); ++p)
  {
    rows[p] = kv[this->ChangedRowSlot[p]];
  }
  double* local = this->ChangedBlock.valuePtr();
  for (std::size_t p = 0; p < this->ChangedBlockSlot.size(); ++p)
  {
    const int q = this->ChangedBlockSlot[p];
    if (q >= 0)
    {
      local[p] = kv[q];
      continue;
    }
    // A diagonal entry (-1 - its unknown), shifted as the solver's factorization was.
    const int r = -1 - q;
    local[p] = r < this->Ny
      ? this->Diagonal[r] + this->FactorDelta * std::max(std::abs(this->Diagonal[r]), 1e-3 * mean)
      : -ConstraintShift;
  }
  return this->ChangedSolver && this->ChangedSolver->Factorize(this->ChangedBlock) == LinearStatus::Ok;
}

bool SaddlePointSystem::AnalyseNow(IterationResult& out)
{
  if (this->HaveFactor)
  {
    this->Solver.Release(); // a factor of the old pattern (Stale) serves no more
  }
  this->AnalysisPending = false;
  this->Stale = false;
  this->HaveFactor = false;
  this->BeforeOuter = std::vector<int>();
  this->BeforeInner = std::vector<int>();
  ++this->Analyses;
  // The unknowns are the same after T1 flips (a flip keeps every index): the ordering may stay.
  const bool same = this->Analyses > 1 && this->N == this->LastN;
  this->LastN = this->N;
  this->Solver.SetSaddlePointBlocks(this->Ny);
  const LinearStatus status = Timed(this->Times.analyse,
    [&]() { return this->Solver.Analyse(this->K, this->O.maxFactorBytes, same); });
  if (status == LinearStatus::TooLarge)
  {
    out.failure = Cat("the factorization of ", this->N, " unknowns would need ",
      std::round(this->Solver.PredictedBytes() / 1048576.0), " MiB, more than the limit of ",
      std::round(this->O.maxFactorBytes / 1048576.0), " MiB");
    out.limit = true;
    return false;
  }
  if (status != LinearStatus::Ok)
  {
    out.failure = this->Solver.Message();
    return false;
  }
  return true;
}

void SaddlePointSystem::Assemble(bool matrix)
{
  const Mesh& m = this->M;
  this->G.setZero(this->Ny);
  this->EnergyGradient.setZero(this->Ny);
  this->C.setZero(this->N - this->Ny);
  double* value = this->K.valuePtr();
  if (matrix)
  {
    std::fill(value, value + this->K.nonZeros(), 0.0);
  }
  FilmTerms t;
  for (std::size_t k = 0; k < this->Films.size(); ++k)
  {
    const Index e = this->Films[k];
    const double w = this->Lambda(m.Face(2 * e)) - this->Lambda(m.Face(2 * e + 1));
    FilmLagrangianTerms(m, e, w, t);
    int idx[5];
    this->FilmColumns(e, idx);
    for (int i = 0; i < 5; ++i)
    {
      if (idx[i] >= 0)
      {
        this->EnergyGradient[idx[i]] += t.lengthGradient[i];
      }
    }
    if (matrix)
    {
      const int* slot = this->FilmSlot.data() + 15 * k;
      for (int q = 0; q < 15; ++q)
      {
        if (slot[q] >= 0)
        {
          value[slot[q]] += t.hessian[q];
        }
      }
    }
  }
  this->G = this->EnergyGradient;
  for (Index f : this->Faces)
  {
    const bool constrained = this->Row[f] >= 0;
    if (!constrained && !this->IsPatch)
    {
      continue; // the reference cell: no multiplier
    }
    const double lambda = this->Lambda(f);
    const double scale = 1.0 / m.cells[f].targetArea;
    const int* slot = this->CellSlot.data() + this->CellSlotStart[f];
    int q = 0;
    CellAreaGradient(m, f, [&](int kind, Index i, double v) {
      const int c = this->Column(kind, i);
      if (c < 0)
      {
        return;
      }
      this->G[c] -= lambda * v;
      if (matrix && constrained)
      {
        value[slot[q++]] += scale * v;
      }
    });
    if (constrained)
    {
      this->C[this->Row[f] - this->Ny] = AreaResidual(m, f);
    }
  }
  if (matrix)
  {
    for (int i = 0; i < this->N; ++i)
    {
      this->Diagonal[i] = value[this->DiagonalSlot[i]];
    }
  }
}

LinearStatus SaddlePointSystem::FactorizeShifted(double delta)
{
  double* value = this->K.valuePtr();
  // delta times |H_ii| (Marquardt's scaling: stiff films get a stiff shift), at least delta times
  // a small fraction of the mean, so that no unknown goes without.
  double mean = 0.0;
  for (int i = 0; i < this->Ny; ++i)
  {
    mean += std::abs(this->Diagonal[i]) / std::max(this->Ny, 1);
  }
  auto shift = [&](int i, double d) {
    value[this->DiagonalSlot[i]] =
      this->Diagonal[i] + d * std::max(std::abs(this->Diagonal[i]), 1e-3 * mean);
  };
  this->FactorRegional = !this->RegionDelta.empty();
  if (!this->FactorRegional)
  {
    for (int i = 0; i < this->Ny; ++i)
    {
      shift(i, delta);
    }
  }
  else
  {
    const std::vector<double>& region = this->RegionDelta;
    for (Index v : this->Junctions)
    {
      const double d = std::max(delta, region[v]);
      shift(this->JunctionColumn[v], d);
      shift(this->JunctionColumn[v] + 1, d);
    }
    for (Index e : this->Films)
    {
      const Index h = 2 * e;
      shift(this->FilmColumn[e],
        std::max(delta, std::max(region[this->M.Origin(h)], region[this->M.Dest(h)])));
    }
  }
  for (int i = this->Ny; i < this->N; ++i)
  {
    value[this->DiagonalSlot[i]] = -ConstraintShift;
  }
  ++this->Factorizations;
  const LinearStatus status =
    Timed(this->Times.factorize, [&]() { return this->Solver.Factorize(this->K); });
  this->HaveFactor = status == LinearStatus::Ok;
  this->FactorDelta = delta;
  return status;
}

bool SaddlePointSystem::RaiseRegion(const std::vector<Index>& cells, double delta)
{
  if (this->RegionDelta.empty())
  {
    this->RegionDelta.assign(this->Nv, 0.0);
  }
  std::vector<Index> junctions;
  for (Index f : cells)
  {
    this->VisitNearJunctions(f, [&](Index v) { junctions.push_back(v); });
  }
  std::sort(junctions.begin(), junctions.end());
  junctions.erase(std::unique(junctions.begin(), junctions.end()), junctions.end());
  for (Index v : junctions)
  {
    const double d = std::max(delta, this->RegionDelta[v]);
    if ((d <= DeltaMin ? DeltaFirst : DeltaGrow * d) > DeltaMax)
    {
      return false;
    }
  }
  for (Index v : junctions)
  {
    const double d = std::max(delta, this->RegionDelta[v]);
    this->RegionDelta[v] = std::max(this->RegionDelta[v], d <= DeltaMin ? DeltaFirst : DeltaGrow * d);
  }
  return true;
}

void SaddlePointSystem::ConstraintProduct(const Eigen::VectorXd& dy, Eigen::VectorXd& out) const
{
  out.setZero(this->N - this->Ny);
  const int* outer = this->K.outerIndexPtr();
  const int* inner = this->K.innerIndexPtr();
  const double* value = this->K.valuePtr();
  for (int j = 0; j < this->Ny; ++j)
  {
    for (int p = outer[j]; p < outer[j + 1]; ++p)
    {
      if (inner[p] >= this->Ny)
      {
        out[inner[p] - this->Ny] += value[p] * dy[j];
      }
    }
  }
}

double SaddlePointSystem::Energy() const
{
  double length = 0.0; // of the films that move (the others are constant)
  for (Index e : this->Films)
  {
    const Vec2 c = this->M.Chord(2 * e);
    length += ArcLength(this->M.bulges[e], Norm(c));
  }
  return 2.0 * length;
}

double SaddlePointSystem::AbsoluteConstraints() const
{
  // A cell that a step empties (or turns inside out) is no foam: the merit is infinite there.
  double sum = 0.0;
  for (Index f : this->Faces)
  {
    const double c = AreaResidual(this->M, f);
    if (!(c > -1.0 + MinimumAreaFraction))
    {
      return std::numeric_limits<double>::infinity();
    }
    sum += this->Row[f] >= 0 ? std::abs(c) : 0.0;
  }
  return sum;
}

double SaddlePointSystem::LagrangianValue() const
{
  double value = this->Energy();
  for (Index f : this->Faces)
  {
    if (this->Row[f] >= 0)
    {
      value -= this->Lambda(f) * (CellArea(this->M, f) - this->M.cells[f].targetArea);
    }
  }
  return value;
}

void SaddlePointSystem::SetTrial(double alpha)
{
  Mesh& m = this->M;
  this->Saved.Restore(m);
  const bool local = !this->Local.empty();
  for (Index v : this->Junctions)
  {
    const double a = local ? alpha * this->Local[v] : alpha;
    m.junctions[v].pos.x += a * this->Step[this->JunctionColumn[v]];
    m.junctions[v].pos.y += a * this->Step[this->JunctionColumn[v] + 1];
  }
  for (Index e : this->Films)
  {
    const double a = local ? alpha * std::min(this->Local[m.Origin(2 * e)], this->Local[m.Dest(2 * e)]) : alpha;
    m.bulges[e] += a * this->Step[this->FilmColumn[e]];
  }
  // dmu_f = -w_f, lambda = mu / A*: the pressures move by gamma * dlambda.
  for (Index f : this->Faces)
  {
    if (this->Row[f] >= 0)
    {
      m.cells[f].pressure -= alpha * this->O.gamma * this->Step[this->Row[f]] / m.cells[f].targetArea;
    }
  }
}

IterationResult SaddlePointSystem::Iterate()
{
  IterationResult out;
  Mesh& m = this->M;
  if (this->ChordReady && this->ChordStep(out))
  {
    return out;
  }
  if (this->AnalysisPending)
  {
    // The flips' factorization made no step at all: not again in this solve.
    this->StaleRefused = this->StaleRefused || this->StaleTaken == 0;
    if (!this->AnalyseNow(out))
    {
      return out;
    }
  }
  this->Assemble(true);
  const double residual0 = this->ResidualNorm();
  if (!std::isfinite(residual0))
  {
    out.failure = Cat("the equations are not finite: ", this->Worst());
    return out;
  }
  this->LargestResidual = std::max(this->LargestResidual, residual0);
  if (this->Solver.Iterative())
  {
    // Eisenstat and Walker's second forcing term for an iterative back-end (as for the chord
    // steps): 0.9 times the square of the residual's last ratio, and not below 0.9 times the
    // square of the last forcing where that is above 0.1 (their safeguard), within
    // [IterativeForcingMin, IterativeForcing]; a rise of the residual (flips) asks the least.
    const double ratio = this->PreviousResidual > 0.0 ? residual0 / this->PreviousResidual : 1.0;
    double eta = 0.9 * ratio * ratio;
    if (0.9 * this->Forcing * this->Forcing > 0.1)
    {
      eta = std::max(eta, 0.9 * this->Forcing * this->Forcing);
    }
    this->Forcing = std::clamp(eta, IterativeForcingMin, IterativeForcing);
    this->Solver.SetSolveTolerance(this->Forcing);
  }
  this->PreviousResidual = residual0;
  const int constraints = this->Constraints();
  this->Saved.Save(m);
  this->MarkSimple();
  const Eigen::VectorXd energyGradient = this->EnergyGradient;
  const Eigen::VectorXd gradient0 = this->G;
  const Eigen::VectorXd constraint0 = this->C;
  const double c1 = constraint0.lpNorm<1>();
  const double energy0 = this->Energy();
  // The shift of H is both the inertia correction and the step control: it starts where the last
  // iteration left it, grows until the matrix has the inertia of a stable foam (one negative
  // eigenvalue per constraint) and the step is taken, and falls after a good step (as
  // Levenberg-Marquardt's damping does). A step is only ever taken with the right inertia: it is
  // a descent direction of the merit, and no saddle attracts it.
  double delta = std::max(DeltaMin, this->LastDelta);
  if (this->AfterFlips)
  {
    // A batch of flips leaves a transition-state saddle (one extra negative eigenvalue per
    // flip or so) more often than not: the smallest shift is not tried first (measured: the
    // 10,000-cell warm frame 9 -> 6 factorizations, four Figure-6 steps 123 -> 111).
    delta = std::max(delta, DeltaFirst);
  }
  this->AfterFlips = false;
  std::string trace;
  int tangledRuns = 0;
  std::vector<Index> tangled; // the cells that looped at the last trial
  std::vector<Index> tangledFull; // ... at the full step, and by a film it turned round
  std::vector<Index> lastTangled; // ... at the last trial of the last factorization
  // The cells a regional shift may serve: few of them tangled, in a network of enough cells.
  const std::size_t regionCells =
    static_cast<std::size_t>(RegionShare * static_cast<double>(this->Faces.size()));
  for (; delta <= DeltaMax; delta = delta <= DeltaMin ? DeltaFirst : DeltaGrow * delta)
  {
    const LinearStatus status = this->FactorizeShifted(delta);
    if (status != LinearStatus::Ok && status != LinearStatus::Failed)
    {
      out.failure = this->Solver.Message();
      return out;
    }
    const int negative = status == LinearStatus::Ok ? this->Solver.NegativeEigenvalues() : -2;
    if (TraceNewton())
    {
      char text[64]; // the shift, and the negative eigenvalues beyond a stable foam's
      std::snprintf(text, sizeof text, " d%.3g:%d", delta, negative - constraints);
      trace += text;
    }
    // The inertia-free test (Chiang & Zavala 2016, "An inertia-free filter line-search algorithm
    // for large-scale nonlinear programming"): a few negative eigenvalues too many need not
    // spoil the step, if it curves upwards along itself; the line search then decides. The
    // shift grows only where that fails (measured: raw 10^5-cell starts, periodic 107 -> 91
    // factorizations, free 113 -> 102; see NewtonOptions::inertiaFreeSteps, off by default).
    // A back-end that does not know the inertia (an iterative one, -1) always takes the test.
    const bool inertiaUnknown = status == LinearStatus::Ok && negative == -1;
    const bool inertiaOk = negative == constraints;
    const bool inertiaFree = inertiaUnknown || (!inertiaOk && this->O.inertiaFreeSteps &&
      status == LinearStatus::Ok && negative > constraints &&
      residual0 > InertiaFreeResidual * this->LargestResidual);
    if (!(inertiaOk || inertiaFree))
    {
      continue;
    }
    if (!this->SolveStep())
    {
      if (TraceNewton())
      {
        trace += Cat(" solve failed (", this->Solver.Message(), ")");
      }
      continue;
    }
    // The merit E / gamma + nu |c|_1 and its slope along the step (the slope of |c|_1 from B dy,
    // which is -c up to the constraint block's tiny shift); the curvature dy^T (H + delta D) dy
    // from the first block row, (H + delta D) dy = -g - B^T w.
    const Eigen::VectorXd dy = this->Step.head(this->Ny);
    const Eigen::VectorXd w = this->Step.tail(this->N - this->Ny);
    this->ConstraintProduct(dy, this->Bdy);
    const double slopeE = energyGradient.dot(dy);
    // (An iterative solve satisfies that row only to its tolerance: there, from K itself, whose
    // first block row gives (H + delta D) dy + B^T w.)
    const double curvature = inertiaUnknown
      ? dy.dot((this->K.selfadjointView<Eigen::Lower>() * this->Step).head(this->Ny)) -
        w.dot(this->Bdy)
      : -gradient0.dot(dy) - w.dot(this->Bdy);
    if (inertiaFree)
    {
      double scale = 0.0;
      for (int i = 0; i < this->Ny; ++i)
      {
        scale += std::abs(this->Diagonal[i]) * dy[i] * dy[i];
      }
      const double least = inertiaUnknown ? UnknownInertiaCurvature : InertiaFreeCurvature;
      if (!(curvature >= least * scale))
      {
        if (TraceNewton())
        {
          trace += " c-";
        }
        continue;
      }
      if (TraceNewton())
      {
        trace += " c+";
      }
    }
    if (!this->SplitMultipliers(delta, gradient0))
    {
      continue;
    }
    double slopeC = 0.0, muPlusMax = 0.0;
    for (int i = 0; i < this->Bdy.size(); ++i)
    {
      slopeC += constraint0[i] != 0.0 ? (constraint0[i] > 0.0 ? this->Bdy[i] : -this->Bdy[i])
                                      : std::abs(this->Bdy[i]);
    }
    for (Index f : this->Faces)
    {
      if (this->Row[f] >= 0)
      {
        muPlusMax = std::max(muPlusMax,
          std::abs(m.cells[f].targetArea * this->Lambda(f) - this->Step[this->Row[f]]));
      }
    }
    // Exact penalty, chosen afresh for each step: above the multipliers, at least the energy of a
    // cell's boundary (the scale at which a cell's area is worth its films: a raw start has no
    // pressures yet, and a tiny nu would trade whole cells for length), and as Nocedal & Wright's
    // rule (18.36) asks where the step lowers a violation worth the name (near feasibility the
    // rule asks for ever larger penalties and, kept, they freeze the angles), capped at a
    // thousand times the rest.
    const double base = std::max(1.1 * muPlusMax, this->PenaltyFloor);
    this->Nu = base;
    if (slopeC < 0.0 && c1 > this->O.areaTolerance * static_cast<double>(constraint0.size()))
    {
      const double rule = (slopeE + 0.5 * std::max(curvature, 0.0)) / ((1.0 - PenaltyRho) * -slopeC);
      this->Nu = std::max(base, std::min(rule, PenaltyCap * base));
    }
    const double slope = slopeE + this->Nu * slopeC;
    const double merit0 = energy0 + this->Nu * c1;
    double alpha = 1.0;
    bool onlyBroken = true; // every trial of this factorization tangled a cell
    std::size_t firstTangled = 0; // how many cells looped at its first trial
    for (int halving = 0; halving < LineSearchSteps; ++halving, alpha *= 0.5)
    {
      this->Local.clear();
      this->SetTrial(alpha);
      // A step that would tangle a few cells is cut back there only (halving the step of their
      // junctions and films, up to LocalHalvings times): on a large network some cell somewhere
      // almost always tangles at the full step, and a global cut slowed everything down.
      bool broken = this->Breaks() || this->ReversedFilms(false);
      for (int local = 0; broken && local < LocalHalvings; ++local)
      {
        if (this->Local.empty())
        {
          this->Local.assign(this->Nv, 1.0);
        }
        // The cells that tangle, or that border a film the step turns round: their junctions and
        // those of their neighbours take a smaller share.
        std::vector<char> cut(m.NumberOfFaces(), 0);
        for (Index f : this->Faces)
        {
          cut[f] = this->Loops(f);
        }
        this->ReversedFilms(true, &cut);
        bool found = false;
        for (Index f : this->Faces)
        {
          if (!cut[f])
          {
            continue;
          }
          found = true;
          this->VisitNearJunctions(
            f, [&](Index v) { this->Local[v] = std::min(this->Local[v], 0.5); });
        }
        if (!found)
        {
          break; // a bulge left (-pi, pi): cut everything
        }
        for (double& x : this->Local)
        {
          x = x < 1.0 ? std::pow(0.5, local + 1) : 1.0;
        }
        this->SetTrial(alpha);
        broken = this->Breaks() || this->ReversedFilms(false);
      }
      if (broken)
      {
        // The looping cells at the first and the last trial (the rule after the line search).
        if (halving == 0 || halving == LineSearchSteps - 1 || TraceNewton())
        {
          tangled.clear();
          for (Index f : this->Faces)
          {
            if (this->Loops(f))
            {
              tangled.push_back(f);
            }
          }
        }
        if (halving == 0)
        {
          firstTangled = tangled.size();
        }
        if (halving == 0 && this->O.regionalShift)
        {
          // ... and those by a film the step turned round: where a regional shift would go.
          std::vector<char> mark(m.NumberOfFaces(), 0);
          for (Index f : tangled)
          {
            mark[f] = 1;
          }
          this->ReversedFilms(true, &mark);
          tangledFull.clear();
          for (Index f : this->Faces)
          {
            if (mark[f])
            {
              tangledFull.push_back(f);
            }
          }
        }
        if (TraceNewton())
        {
          int bulges = 0;
          for (Index e : this->Films)
          {
            bulges += !(std::abs(m.bulges[e]) < Pi);
          }
          // b<films beyond pi>/<cells looping>/<a film turned round>
          trace += Cat(" b", bulges, "/", tangled.size(), "/", static_cast<int>(this->ReversedFilms(false)));
        }
        continue;
      }
      const bool cutByTangles = onlyBroken && halving > 0; // every longer trial tangled a cell
      onlyBroken = false;
      double violation = this->AbsoluteConstraints();
      double merit = this->Energy() + this->Nu * violation;
      bool armijo = std::isfinite(merit) && slope < 0.0 &&
        merit <= merit0 + (this->Local.empty() ? Armijo * alpha * slope : 0.0);
      this->Assemble(false);
      double ratio = this->ResidualNorm() / residual0;
      // A step that lowers the residual of the equations and at most doubles the area errors is
      // taken too: near the solution the merit can refuse full Newton steps (the Maratos effect),
      // and on raw starts the residual finds stable equilibria in far fewer steps (measured: an
      // 80-cell raw cluster in 20 iterations instead of more than 200); trading a cell's area for
      // angles is no progress. Either way the step has the inertia of a stable foam, which drives
      // it away from saddles.
      auto lowering = [&]() {
        return std::isfinite(ratio) && ratio < 1.0 && violation <= 2.0 * c1 + 1e-12 * constraint0.size();
      };
      bool lowers = lowering();
      bool corrected = false;
      if (!armijo && !lowers && alpha == 1.0 && this->Local.empty() &&
        c1 <= SecondOrderAreaError * static_cast<double>(constraint0.size()))
      {
        // Second-order correction (Nocedal & Wright, section 18.3), from a state that nearly
        // meets the areas but not the angles (e.g. after the cells around a flip were relaxed
        // in a settled network, T1Options::settledArea): the full
        // step left the constraints' curvature behind and raised the area errors (the Maratos
        // effect); the same factorization gives the least change that restores
        // the areas, (K) [d2; w2] = [0; -c(y + dy)], one solve, and y + dy + d2 is tried.
        Eigen::VectorXd correction(this->N);
        correction.head(this->Ny).setZero();
        correction.tail(this->N - this->Ny) = -this->C;
        if (this->TimedSolve(correction))
        {
          this->Step += correction;
          this->SetTrial(1.0);
          if (!this->Breaks() && !this->ReversedFilms(false))
          {
            violation = this->AbsoluteConstraints();
            merit = this->Energy() + this->Nu * violation;
            armijo = std::isfinite(merit) && slope < 0.0 && merit <= merit0 + Armijo * slope;
            this->Assemble(false);
            ratio = this->ResidualNorm() / residual0;
            lowers = lowering();
            corrected = armijo || lowers;
          }
          if (!corrected)
          {
            this->Step -= correction;
          }
        }
      }
      if ((armijo || lowers) && inertiaFree && !inertiaUnknown && !(ratio >= InertiaFreeRatio))
      {
        // Near a stationary point, which may be a saddle (a 12-sided flower's perturbed
        // equilibrium, 9 negative eigenvalues too many, was reached in one such step): made
        // again with the inertia right.
        if (TraceNewton())
        {
          trace += " r-";
        }
        break;
      }
      if (armijo || lowers)
      {
        out.accepted = true;
        out.step = alpha;
        this->InertiaFreeSteps += inertiaFree && !inertiaUnknown;
        // Little progress: e.g. a film creeping towards collapse in a topology whose stationary
        // point is a saddle (the shift keeps the inertia right and the steps short).
        out.stalled = ratio > StalledRatio;
        double cut = alpha < 1.0 ? 4.0 : (ratio < 0.1 ? 1e-3 : (ratio < 0.5 ? 0.1 : 0.5));
        bool region = false;
        for (double& d : this->RegionDelta)
        {
          d = d * RegionDecay > delta ? d * RegionDecay : 0.0;
          region = region || d > 0.0;
        }
        if (!region)
        {
          this->RegionDelta.clear();
        }
        if (this->O.regionalShift && cutByTangles && tangledFull.size() <= regionCells &&
          this->RaiseRegion(tangledFull, delta))
        {
          cut = 1.0; // only the few cells that tangled the full step need a larger shift
          ++this->RegionalSteps;
        }
        if (alpha == 1.0 && this->Local.empty() && ratio < 1.0 && !corrected)
        {
          // Trust-region test on the merit: when the full step achieved more than 3/4 of the
          // reduction its quadratic model predicted, the model is good and the shift drops
          // faster (measured: 10,000-cell coarsening steps 31/23/28 Newton iterations instead
          // of 35/27/28, a raw 3,000-cell start 33 instead of 35; cutting to 0.03 or 0.01 was
          // worse on raw starts).
          double shift = 0.0; // dy' (K - D) dy: the shift added to the diagonal
          for (int i = 0; i < this->Ny; ++i)
          {
            shift += (this->K.valuePtr()[this->DiagonalSlot[i]] - this->Diagonal[i]) * dy[i] * dy[i];
          }
          double after = 0.0; // |c + B dy|_1: the linearised constraints after the step
          for (int i = 0; i < this->Bdy.size(); ++i)
          {
            after += std::abs(constraint0[i] + this->Bdy[i]);
          }
          const double predicted = -(slopeE + 0.5 * (curvature - shift)) + this->Nu * (c1 - after);
          if (predicted > 0.0 && merit0 - merit > 0.75 * predicted)
          {
            cut = std::min(cut, 0.1);
          }
        }
        this->LastDelta = delta * cut < 1e-9 ? 0.0 : delta * cut;
        if (TraceNewton())
        {
          std::size_t regional = 0; // junctions with a regional shift now
          for (double d : this->RegionDelta)
          {
            regional += d > 0.0;
          }
          std::fprintf(stderr,
            "newton %s n=%d r0=%.3g:%s -> a=%g local=%d ratio=%.3g %s%s region=%zu\n",
            this->IsPatch ? "patch" : "whole", this->N, residual0, trace.c_str(), alpha,
            static_cast<int>(!this->Local.empty()), ratio, armijo ? "armijo" : "lowers",
            corrected ? " soc" : "", regional);
        }
        // (Not a factorization at a wrong inertia: a chord step's GMRES would inherit it.)
        this->ChordReady = this->O.chordSteps && alpha == 1.0 && delta <= ChordShift(this->N) &&
          ratio <= ChordRatio && !inertiaFree;
        this->LastRatio = ratio;
        return out;
      }
    }
    this->Saved.Restore(m);
    this->Assemble(false);
    if (TraceNewton())
    {
      trace += " f";
    }
    // Cells that loop at every trial of two shifts in a row, as many at a quarter of the step
    // as at the full one (their own share cut 16-fold too): shorter steps do not help them (in
    // the traces, none did up to a shift of 1e8). With flips on, the iteration is refused at
    // once and the Newton loop repairs them (a flip at each one's worst junction) instead of
    // growing the shift through ten more factorizations (measured: a 40,000-cell coarsening
    // step had 8 such refusals of 10 factorizations each). Where halving the step untangles
    // some (a raw start: 59, 40, 18 cells at 1, 1/2, 1/4), the shift grows as before.
    // Or, from a shift of SameCellsShift on, the same cells as at the last shift's last trial: a
    // shift eight times larger did not help them either (measured: a raw 10^5-cell start grew
    // the shift from 6.55 to 1.1e8, nine factorizations, with 2 cells looping at the full step
    // and 1 at its half and quarter; a raw 10^6-cell one from 41.9 to 2.68e3, with 2 and 1).
    // Below it, larger shifts do untangle such cells: the first iterations of six raw
    // 3,000-cell tori were refused at 8e-4 and 6.4e-3, and are taken at 0.05-3.3 (of 30 raw
    // 3,000-cell tori, 1,075 -> 1,031 factorizations).
    const bool same = delta >= SameCellsShift && tangled == lastTangled;
    const bool stuck =
      onlyBroken && !tangled.empty() && (tangled.size() >= firstTangled || same);
    lastTangled = onlyBroken ? tangled : std::vector<Index>();
    tangledRuns = stuck ? tangledRuns + 1 : 0;
    if (tangledRuns >= 2 && this->O.t1.distance > 0.0)
    {
      out.tangled = tangled;
      break;
    }
  }
  this->Saved.Restore(m);
  if (TraceNewton())
  {
    std::fprintf(stderr, "newton %s n=%d r0=%.3g:%s -> refused\n", this->IsPatch ? "patch" : "whole",
      this->N, residual0, trace.c_str());
  }
  out.stalled = true;
  return out;
}

void SaddlePointSystem::MarkSimple()
{
  if (!this->IsPatch)
  {
    SimpleCells(this->M, this->Simple);
    return;
  }
  this->Simple.assign(this->M.NumberOfFaces(), 0);
  for (Index f : this->Faces)
  {
    this->Simple[f] = std::abs(CellTurning(this->M, f) - 2.0 * Pi) < Pi;
  }
}

bool SaddlePointSystem::Breaks() const
{
  if (!this->IsPatch)
  {
    return StepBreaksCells(this->M, this->Simple);
  }
  for (Index e : this->Films)
  {
    if (!(std::abs(this->M.bulges[e]) < Pi))
    {
      return true;
    }
  }
  for (Index f : this->Faces)
  {
    if (this->Loops(f))
    {
      return true;
    }
  }
  return false;
}

bool SaddlePointSystem::Converged() const
{
  const Mesh& m = this->M;
  for (Index f : this->Faces)
  {
    if (this->Row[f] >= 0 && !(std::abs(AreaResidual(m, f)) <= 0.1 * this->O.areaTolerance))
    {
      return false;
    }
  }
  for (Index v : this->Junctions)
  {
    double a[3];
    JunctionAngles(m, v, a);
    for (double x : a)
    {
      if (!(std::abs(x - TwoPiOverThree) <= 0.1 * this->O.angleTolerance))
      {
        return false;
      }
    }
  }
  return true;
}

bool SaddlePointSystem::ReversedFilms(bool all, std::vector<char>* mark) const
{
  const Mesh& m = this->M;
  const double shortest = this->O.t1.distance > 0.0 ? this->O.t1.distance : 1e-3;
  bool any = false;
  for (Index e : this->Films)
  {
    const Index a = m.Origin(2 * e), b = m.Dest(2 * e);
    const Vec2 now = m.Chord(2 * e);
    const Vec2 before = this->Saved.positions[b] + m.OffsetVector(2 * e) - this->Saved.positions[a];
    if (Dot(now, before) <= 0.0 && Dot(before, before) > shortest * shortest)
    {
      any = true;
      if (mark)
      {
        (*mark)[m.Face(2 * e)] = 1;
        (*mark)[m.Face(2 * e + 1)] = 1;
      }
      if (!all)
      {
        return true;
      }
    }
  }
  return any;
}

bool SaddlePointSystem::ChordStep(IterationResult& out)
{
  // Near an equilibrium (the last step was a full Newton step of a small shift that cut the
  // residual well): a step with the last factorization as GMRES's preconditioner costs a few
  // solves, not a factorization. Taken if it cuts the residual by ChordRatio again; otherwise a
  // fresh Newton step follows.
  Mesh& m = this->M;
  this->ChordReady = false;
  this->Assemble(true);
  const double before = this->ResidualNorm();
  this->Saved.Save(m);
  this->MarkSimple();
  if (!std::isfinite(before) || !this->KrylovStep())
  {
    return false;
  }
  this->SetTrial(1.0);
  if (!this->Breaks())
  {
    this->Assemble(false);
    if (this->ResidualNorm() <= ChordRatio * before)
    {
      this->LastRatio = this->ResidualNorm() / before;
      out.accepted = true;
      out.step = 1.0;
      this->ChordReady = true;
      this->AfterFlips = false;
      ++this->ChordSteps;
      this->ChordStepsAfterFlips += this->Stale ? 1 : 0;
      this->StaleTaken += this->Stale ? 1 : 0;
      return true;
    }
  }
  this->Saved.Restore(m);
  return false;
}

std::string SaddlePointSystem::Worst() const
{
  int worst = -1;
  double value = -1.0;
  for (int i = 0; i < this->G.size(); ++i)
  {
    const double x = std::isfinite(this->G[i]) ? std::abs(this->G[i]) : 1e300;
    if (x > value)
    {
      value = x;
      worst = i;
    }
  }
  for (int i = 0; i < this->C.size(); ++i)
  {
    const double x = std::isfinite(this->C[i]) ? std::abs(this->C[i]) : 1e300;
    if (x > value)
    {
      value = x;
      worst = this->Ny + i;
    }
  }
  if (worst < 0)
  {
    return "no equations";
  }
  const Mesh& m = this->M;
  const int positions = static_cast<int>(2 * this->Junctions.size());
  if (worst < positions)
  {
    const Index v = this->Junctions[worst / 2];
    return Cat("largest residual ", value, " in the force balance at junction ", v, " (",
      m.junctions[v].pos.x, ", ", m.junctions[v].pos.y, ")");
  }
  if (worst < this->Ny)
  {
    const Index e = this->Films[worst - positions];
    return Cat("largest residual ", value, " in the curvature of film ", e, " between junctions ",
      m.Origin(2 * e), " and ", m.Dest(2 * e));
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (this->Row[f] == worst)
    {
      return Cat("largest residual ", value, " in the area of cell ", f, " (BubbleId ", m.cells[f].id, ")");
    }
  }
  return "?";
}

void SaddlePointSystem::Finish()
{
  if (!this->M.IsPeriodic() || this->IsPatch)
  {
    return;
  }
  // Pressures on a torus are defined up to a constant: keep the start's mean.
  double mean = 0.0;
  for (const Cell& c : this->M.cells)
  {
    mean += c.pressure / this->M.NumberOfFaces();
  }
  const double shift = this->StartMeanPressure - mean;
  for (Cell& c : this->M.cells)
  {
    c.pressure += shift;
  }
}
} // namespace

std::unique_ptr<NewtonSystem> MakeSaddlePointSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver)
{
  return std::make_unique<SaddlePointSystem>(mesh, options, solver);
}

std::vector<char> PatchAround(const Mesh& m, const std::vector<Index>& films, int rings)
{
  std::vector<Index> cells;
  for (Index e : films)
  {
    cells.push_back(m.Face(2 * e));
    cells.push_back(m.Face(2 * e + 1));
    cells.push_back(m.Face(m.NextAround(m.NextAround(2 * e))));
    cells.push_back(m.Face(m.NextAround(m.NextAround(2 * e + 1))));
  }
  return PatchAroundCells(m, cells, rings);
}

std::vector<char> PatchAroundCells(const Mesh& m, const std::vector<Index>& cells, int rings)
{
  std::vector<char> inside(m.NumberOfFaces(), 0);
  std::vector<Index> front;
  auto take = [&](Index f) {
    if (!m.IsGhost(f) && !inside[f])
    {
      inside[f] = 1;
      front.push_back(f);
    }
  };
  for (Index f : cells)
  {
    take(f);
  }
  for (int ring = 0; ring < rings; ++ring)
  {
    std::vector<Index> last;
    last.swap(front);
    for (Index f : last)
    {
      const Index start = m.cells[f].halfEdge;
      Index h = start;
      do
      {
        take(m.Face(Mesh::Twin(h)));
        h = m.Next(h);
      } while (h != start);
    }
  }
  return inside;
}

std::vector<Index> SaddlePointSystem::HotCells(double share, double fraction) const
{
  const Mesh& m = this->M;
  // The equations by their squared residual, largest first (ties by row: the same on every
  // platform): the rows of the junctions (two each) and films, then the cells' area rows.
  std::vector<std::pair<double, int>> rows;
  rows.reserve(this->N);
  double total = 0.0;
  for (int i = 0; i < this->N; ++i)
  {
    const double r = i < this->Ny ? this->G[i] : this->C[i - this->Ny];
    rows.emplace_back(r * r, i);
    total += r * r;
  }
  const std::size_t most = static_cast<std::size_t>(fraction * static_cast<double>(rows.size()));
  if (!(total > 0.0) || !std::isfinite(total) || most == 0)
  {
    return {};
  }
  const auto middle = rows.begin() + static_cast<std::ptrdiff_t>(most);
  std::partial_sort(rows.begin(), middle, rows.end(),
    [](const std::pair<double, int>& a, const std::pair<double, int>& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
  double sum = 0.0;
  std::size_t k = 0;
  for (; k < most && sum < share * total; ++k)
  {
    sum += rows[k].first;
  }
  if (sum < share * total)
  {
    return {}; // spread over the network: no patch
  }
  std::vector<int> rowFace(this->N - this->Ny, -1);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (this->Row[f] >= 0)
    {
      rowFace[this->Row[f] - this->Ny] = static_cast<int>(f);
    }
  }
  // A junction's row marks its three cells, a film's its two, an area row its cell.
  std::vector<char> hot(m.NumberOfFaces(), 0);
  const int junctionRows = static_cast<int>(2 * this->Junctions.size());
  for (std::size_t j = 0; j < k; ++j)
  {
    const int i = rows[j].second;
    if (i >= this->Ny)
    {
      if (rowFace[i - this->Ny] >= 0)
      {
        hot[rowFace[i - this->Ny]] = 1;
      }
    }
    else if (i < junctionRows)
    {
      Index h = m.junctions[this->Junctions[i / 2]].halfEdge;
      for (int c = 0; c < 3; ++c, h = m.NextAround(h))
      {
        hot[m.Face(h)] = 1;
      }
    }
    else
    {
      const Index e = this->Films[i - junctionRows];
      hot[m.Face(2 * e)] = 1;
      hot[m.Face(2 * e + 1)] = 1;
    }
  }
  std::vector<Index> out;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (hot[f] && !m.IsGhost(f))
    {
      out.push_back(f);
    }
  }
  return out;
}

PatchResult RelaxPatch(Mesh& m, const NewtonOptions& o, const std::vector<char>& patch,
  int maxIterations)
{
  PatchResult out;
  // The patch is small: the sequential direct solver, on every rank alike (auto: in double at a
  // patch's size, below MixedBytes).
  const LinearBackend backend =
    o.linearSolver == LinearBackend::Petsc || o.linearSolver == LinearBackend::MumpsMixed ||
      o.linearSolver == LinearBackend::Iterative
    ? LinearBackend::Auto
    : o.linearSolver;
  std::unique_ptr<LinearSolver> solver = MakeLinearSolver(MatrixKind::Indefinite, backend);
  if (!solver)
  {
    return out;
  }
  StateCopy start;
  start.Save(m);
  SaddlePointSystem s(m, o, *solver, &patch);
  // The films between two cells of the patch that are not already short: one that falls below a
  // quarter of T_dist collapses (the patch cannot flip it).
  const double collapse = 0.25 * o.t1.distance;
  std::vector<Index> films;
  for (Index e = 0; e < m.NumberOfFilms() && collapse > 0.0; ++e)
  {
    if (patch[m.Face(2 * e)] && patch[m.Face(2 * e + 1)] && Norm(m.Chord(2 * e)) >= collapse)
    {
      films.push_back(e);
    }
  }
  IterationResult built;
  if (s.Rebuild(built))
  {
    out.unknowns = s.PrimalUnknowns() + s.Constraints();
    for (; out.iterations < maxIterations && !out.converged && !out.collapsed; ++out.iterations)
    {
      const IterationResult step = s.Iterate();
      if (!step.failure.empty() || !step.accepted)
      {
        out.tangled = step.tangled;
        break;
      }
      out.converged = s.Converged();
      for (std::size_t k = 0; k < films.size() && !out.converged && !out.collapsed; ++k)
      {
        out.collapsed = Norm(m.Chord(2 * films[k])) < collapse;
      }
    }
  }
  out.factorizations = s.Factorizations;
  if (!out.converged && !out.collapsed && TraceNewton())
  {
    double shortest = std::numeric_limits<double>::infinity(); // the patch's shortest film
    for (Index e = 0; e < m.NumberOfFilms(); ++e)
    {
      if (patch[m.Face(2 * e)] && patch[m.Face(2 * e + 1)])
      {
        shortest = std::min(shortest, Norm(m.Chord(2 * e)));
      }
    }
    std::fprintf(stderr, "patch not converged: %d iterations, shortest film %.3g (T_dist %.3g)\n",
      out.iterations, shortest, o.t1.distance);
  }
  if (!out.converged && !out.collapsed)
  {
    start.Restore(m);
    return out;
  }
  for (Index v : s.MovingJunctions())
  {
    m.WrapJunction(v); // on a torus, back into the periodic rectangle
  }
  return out;
}

PatchResult RelaxPatchParts(Mesh& m, const NewtonOptions& o, const std::vector<char>& patch,
  int maxIterations)
{
  PatchResult out;
  out.parts = 0;
  out.converged = true;
  std::vector<char> seen(m.NumberOfFaces(), 0);
  std::vector<char> part(m.NumberOfFaces(), 0);
  std::vector<Index> cells;
  for (Index start = 0; start < m.NumberOfFaces(); ++start)
  {
    if (!patch[start] || seen[start] || m.IsGhost(start))
    {
      continue;
    }
    // The part of `start`: a breadth-first walk over the films between cells inside.
    cells.assign(1, start);
    seen[start] = 1;
    for (std::size_t k = 0; k < cells.size(); ++k)
    {
      const Index first = m.cells[cells[k]].halfEdge;
      Index h = first;
      do
      {
        const Index g = m.Face(Mesh::Twin(h));
        if (patch[g] && !seen[g] && !m.IsGhost(g))
        {
          seen[g] = 1;
          cells.push_back(g);
        }
        h = m.Next(h);
      } while (h != first);
    }
    ++out.parts;
    for (Index f : cells)
    {
      part[f] = 1;
    }
    const PatchResult p = RelaxPatch(m, o, part, maxIterations);
    out.iterations = std::max(out.iterations, p.iterations);
    out.factorizations += p.factorizations;
    out.unknowns += p.unknowns;
    for (Index f : cells)
    {
      part[f] = 0;
    }
    out.partsConverged += p.converged;
    out.partsCollapsed += p.collapsed;
    out.converged = out.converged && p.converged;
    out.tangled.insert(out.tangled.end(), p.tangled.begin(), p.tangled.end());
  }
  return out;
}

SaddlePointInertia InertiaOf(const Mesh& mesh, double gamma)
{
  SaddlePointInertia out;
  Mesh m = mesh;
  NewtonOptions o;
  o.gamma = gamma;
  std::unique_ptr<LinearSolver> solver = MakeLinearSolver(MatrixKind::Indefinite);
  SaddlePointSystem s(m, o, *solver);
  IterationResult r;
  if (!s.Rebuild(r))
  {
    out.negative = -1;
    return out;
  }
  s.Assemble(true);
  out.unknowns = s.PrimalUnknowns();
  out.constraints = s.Constraints();
  out.negative = s.FactorizeShifted(DeltaMin) == LinearStatus::Ok ? solver->NegativeEigenvalues() : -1;
  return out;
}

bool SaddlePointStepPressures(const Mesh& mesh, double gamma, double delta, std::vector<double>& change)
{
  Mesh m = mesh;
  NewtonOptions o;
  o.gamma = gamma;
  std::unique_ptr<LinearSolver> solver = MakeLinearSolver(MatrixKind::Indefinite);
  if (!solver)
  {
    return false;
  }
  SaddlePointSystem s(m, o, *solver);
  IterationResult r;
  if (!s.Rebuild(r))
  {
    return false;
  }
  s.Assemble(true);
  const Eigen::VectorXd gradient = s.Gradient();
  if (s.FactorizeShifted(delta) != LinearStatus::Ok || !s.SolveAndSplit(delta, gradient))
  {
    return false;
  }
  std::vector<double> before(m.NumberOfFaces());
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    before[f] = m.cells[f].pressure;
  }
  s.SetFullStep();
  change.resize(m.NumberOfFaces());
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    change[f] = m.cells[f].pressure - before[f];
  }
  return true;
}

void SaddlePointPieces(const Mesh& mesh, double gamma, Eigen::VectorXd& gradient,
  Eigen::SparseMatrix<double>& lowerK, Eigen::VectorXd& constraints, double& lagrangian)
{
  Mesh m = mesh;
  NewtonOptions o;
  o.gamma = gamma;
  std::unique_ptr<LinearSolver> solver = MakeLinearSolver(MatrixKind::Indefinite);
  SaddlePointSystem s(m, o, *solver);
  IterationResult r;
  s.Rebuild(r);
  s.Assemble(true);
  gradient = s.Gradient();
  lowerK = s.Matrix();
  constraints = s.ConstraintResiduals();
  lagrangian = s.LagrangianValue();
}

} // namespace foam
