/**
 * @file FoamLinearSolver.h
 * @brief Sparse symmetric linear solvers behind one interface: analyse a pattern once, factorize
 * its values many times, solve; say what the factor will cost before it is made, and why a
 * factorization failed (not positive definite, too large).
 *
 * The shape of Eigen's sparse solvers (analyzePattern / factorize / solve / info) with libigl's
 * split between precomputation and solve. A matrix is given by its lower triangle (the diagonal
 * included) in compressed columns, as Eigen::SparseMatrix<double>; its pattern must not change
 * between Analyse and the factorizations that use that analysis.
 *
 * Back-ends:
 *  - MUMPS (Debian libmumps-seq-dev; multifrontal LDL^T with two-by-two pivots): symmetric
 *    indefinite matrices, with the inertia (the number of negative eigenvalues) of each
 *    factorization; the saddle-point Newton solver's default.
 *  - CHOLMOD (SuiteSparse): supernodal or simplicial Cholesky of positive definite matrices (the
 *    normal equations of Levenberg-Marquardt); its simplicial LDL^T for symmetric quasi-definite
 *    matrices when MUMPS is missing (no pivoting: the inertia is read from D).
 *  - Eigen's SimplicialLDLT: always there; the fallback of both kinds. Ordered by SuiteSparse's
 *    AMD when it is there.
 *  - Auto for indefinite matrices (SizedSolver in FoamLinearSolver.cxx): Eigen's LDL^T where its factor is light
 *    (few operations per unknown: free 10,000-cell networks), MUMPS where it is heavy
 *    (periodic ones, 10^5 cells), and MUMPS again wherever Eigen's factorization fails, its
 *    inertia is in doubt or its solve is inaccurate.
 *  - PETSc (Debian petsc-dev, Open MPI): any of PETSc's solvers through its options database
 *    (prefix foam_, e.g. PETSC_OPTIONS="-foam_ksp_type gmres -foam_pc_type asm"); by default
 *    its Cholesky (LDL^T) with MUMPS, which gives the inertia (NegativeEigenvalues is -1 for a
 *    preconditioner that is no factorization). A field split (-foam_pc_type fieldsplit) gets the
 *    saddle point's two blocks (SetSaddlePointBlocks). The base of runs over MPI ranks; no
 *    iterative configuration has yet been found to converge on the saddle-point systems (see
 *    README).
 */
#ifndef FoamLinearSolver_h
#define FoamLinearSolver_h

#include <Eigen/SparseCore>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace foam
{

/** The lower triangle of a sparse symmetric matrix, compressed columns. */
using SymmetricMatrix = Eigen::SparseMatrix<double>;

enum class LinearStatus
{
  Ok,
  NotPositiveDefinite, ///< a positive definite solver met a matrix that is not
  TooLarge,            ///< the factor would exceed the memory limit (see PredictedBytes)
  Failed               ///< anything else (numerically singular, out of memory, ...): see Message
};

/** The matrices a solver is asked to factor. */
enum class MatrixKind
{
  PositiveDefinite, ///< e.g. the damped normal equations of Levenberg-Marquardt
  Indefinite        ///< symmetric indefinite, e.g. a saddle-point (KKT) system; inertia wanted
};

/** Which back-end (Auto: the best one built in for the kind). */
enum class LinearBackend
{
  Auto,
  Mumps,
  Cholmod,
  Eigen,
  Petsc, ///< PETSc's KSP and PC (its options database)
  MumpsMixed, ///< MUMPS's factor in single precision, its solves refined in double
  /** PETSc's GMRES preconditioned by additive Schwarz (overlapping blocks of the network, each
   *  factorized by MUMPS), solved to a relative residual the Newton sets (Eisenstat-Walker) */
  Iterative
};

const char* LinearBackendName(LinearBackend b);
/** Parses "auto", "mumps", "cholmod", "eigen", "petsc", "mumps-mixed", "iterative"; false
 *  otherwise. */
bool ParseLinearBackend(const std::string& text, LinearBackend& out);
/** Whether the back-end was built in (Auto and Eigen always are). */
bool LinearBackendAvailable(LinearBackend b);

class LinearSolver
{
public:
  virtual ~LinearSolver() = default;
  /** Back-end and method, e.g. "MUMPS LDL^T (AMF ordering)". */
  virtual std::string Name() const = 0;
  /**
   * Orders and analyses the pattern of a (values unused). With a memory limit (bytes, 0: none),
   * TooLarge when the predicted factor exceeds it; nothing is allocated for it then. With
   * `reuseOrdering`, the unknowns are those of the last analysis and the pattern has changed only
   * locally (e.g. after T1 flips): a back-end may keep its fill-reducing ordering and redo only
   * the symbolic factorization.
   */
  virtual LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool reuseOrdering = false) = 0;
  /** Bytes of the factor (and the working memory of the back-end) the analysis predicts. */
  virtual double PredictedBytes() const = 0;
  /** Floating-point operations of one factorization as the analysis predicts them (-1: this
   *  back-end cannot tell). */
  virtual double PredictedFlops() const { return -1.0; }
  /** A hint before Analyse: the unknowns are a saddle point's, the first `primal` of them its
   *  first block (the rest its multipliers). Direct back-ends need no hint. */
  virtual void SetSaddlePointBlocks(int primal) { (void)primal; }
  /** Factorizes a, whose pattern is the analysed one (an iterative back-end builds its
   *  preconditioner). */
  virtual LinearStatus Factorize(const SymmetricMatrix& a) = 0;
  /** The number of negative eigenvalues of the factorized matrix (-1 if this back-end cannot tell). */
  virtual int NegativeEigenvalues() const = 0;
  /** Solves with the last factorization: b in, x out. False on failure. */
  virtual bool Solve(Eigen::VectorXd& x) = 0;
  /** An approximate solve with the last factorization, for a Krylov method's preconditioner
   *  (Solve unless a back-end has a cheaper one: mumps-mixed's single-precision solve without
   *  its refinement). */
  virtual bool Precondition(Eigen::VectorXd& x) { return this->Solve(x); }
  /** Whether Solve is iterative: it solves only to the relative residual SetSolveTolerance
   *  last set, and NegativeEigenvalues cannot tell (-1). */
  virtual bool Iterative() const { return false; }
  /** An iterative back-end's solves stop at this relative residual |b - A x| / |b| (the
   *  Newton's forcing term); direct ones ignore it. */
  virtual void SetSolveTolerance(double relative) { (void)relative; }
  /** An iterative back-end's Krylov iterations over all its solves so far (0: direct). */
  virtual long long KrylovIterations() const { return 0; }
  /** Frees the factorization, the analysis and the working memory kept for them (e.g. before
   *  the analysis of a new pattern, which then need not share the memory with the old factor);
   *  the next call must be Analyse. An ordering kept for `reuseOrdering` stays. Back-ends that
   *  hold little may keep it. */
  virtual void Release() {}
  /** Why the last call failed, in one line. */
  const std::string& Message() const { return this->Why; }

protected:
  std::string Why;
};

/**
 * A solver for the kind from the back-end (Auto: indefinite, Eigen's LDL^T for light factors and
 * MUMPS for the rest, in single precision refined in double above MixedBytes, else CHOLMOD's
 * LDL^T, else Eigen; positive definite CHOLMOD, else Eigen). Null, with the reason, when the
 * back-end is not built in or cannot handle the kind.
 */
std::unique_ptr<LinearSolver> MakeLinearSolver(
  MatrixKind kind, LinearBackend backend = LinearBackend::Auto, std::string* why = nullptr);

/** Auto's factor size (Eigen's prediction, bytes) above which its multifrontal back-end is
 *  mumps-mixed instead of mumps (see SizedSolver in FoamLinearSolver.cxx). */
constexpr double MixedBytes = 1e8;
/** Auto's system size from which the factor counts as heavy and above MixedBytes without
 *  Eigen's analysis (see SizedSolver). */
constexpr double HeavyUnknowns = 4e5;
/** Auto for indefinite matrices with other limits (tests); null without MUMPS. */
std::unique_ptr<LinearSolver> MakeAutoIndefiniteSolver(double mixedBytes, double heavyUnknowns);

// The back-ends (each returns null when it is not built in).
std::unique_ptr<LinearSolver> MakeMumpsSolver(MatrixKind kind);
/** MUMPS in single precision with solves refined in double (FoamLinearSolverMixed.cxx: its
 *  floor on the primal diagonal, and its fall-backs to GMRES and to double). */
std::unique_ptr<LinearSolver> MakeMixedMumpsSolver(MatrixKind kind);
/** MUMPS's factorization in single precision alone (its solves to single precision). */
std::unique_ptr<LinearSolver> MakeSingleMumpsSolver(MatrixKind kind);
std::unique_ptr<LinearSolver> MakeCholmodSolver(MatrixKind kind);
std::unique_ptr<LinearSolver> MakeEigenSolver(MatrixKind kind);
/** PETSc's KSP (`iterative`: LinearBackend::Iterative's GMRES and additive Schwarz, else its
 *  Cholesky with MUMPS; either as PETSc's options database says). */
std::unique_ptr<LinearSolver> MakePetscSolver(MatrixKind kind, bool iterative = false);
/** MUMPS's single-column dgemm and dtrsm calls routed to dgemv and dtrsv so far (see
 *  FoamMumpsBlas.cxx); -1 when MUMPS is not built in. */
long long MumpsSingleColumnBlasCalls();
/** LinearBackend::Iterative's additive-Schwarz blocks: about this many unknowns each, before
 *  their overlap. Measured on the warm free 10,000-cell frame (79,993 unknowns; blocks without
 *  overlap then): 80, 20 and 5 blocks took 139, 46 and 23 s (5,240, 1,831 and 773 Krylov
 *  iterations), the factorization 0.45 s: larger blocks are faster, smaller ones lighter. */
constexpr int IterativeBlockUnknowns = 16000;
/** Sets that size (tests: fewer, so that small networks have several blocks). */
void SetIterativeBlockUnknowns(int unknowns);
/** ... and the rings of the matrix's graph that each block takes beyond itself (its overlap;
 *  -foam_pc_asm_overlap in PETSc's options wins). Measured on the same frame (5 blocks): none,
 *  4, 8 and 16 rings took 896, 483, 198 and 125 Krylov iterations (27.5, 20.8, 13.0 and 13.9
 *  s); one ring did not converge in 15 minutes. A ring of a saddle point's graph is less than a
 *  cell. */
constexpr int IterativeOverlap = 8;
void SetIterativeOverlap(int rings);
/** Whether the PETSc back-end was built in (without starting PETSc). */
bool PetscBuilt();

/**
 * Whether PETSc solvers made from now on divide each system between all ranks of MPI_COMM_WORLD
 * (every rank then runs the same iteration and makes the same calls) or solve alone on their
 * rank (the default: e.g. one run per rank in an ensemble).
 */
void SetPetscDistributed(bool distributed);

/**
 * Runs f with LeakSanitizer's checks off for what this thread allocates in it (built with
 * AddressSanitizer; otherwise just runs f): for PETSc's start and end, where Open MPI (started as
 * a singleton) keeps allocations for the life of the process in code it unloads at the end.
 */
template <typename F>
void WithoutLeakChecks(F&& f);

/** What PreconditionedGmres did. */
struct KrylovResult
{
  bool solved = false;     ///< x is finite (whether or not the tolerance was reached)
  int iterations = 0;      ///< Arnoldi steps (each one solve with the preconditioner and one product)
  double residual = 1.0;   ///< |b - A x| / |b| at the end
  /** The smallest real part of the Ritz values of A M^-1 (the eigenvalues of the Arnoldi
   *  Hessenberg matrix). With M a factorization of A + S, S positive semidefinite, and M of the
   *  inertia A should have, a real part at or below zero says A has lost that inertia. */
  double smallestRitz = 0.0;
};

/**
 * GMRES on A x = b (A given by its lower triangle), preconditioned on the right by the
 * factorization that `preconditioner` holds (its Solve), from x = 0, until the residual is
 * `tolerance` |b| or after maxIterations steps; no restart. Written here rather than taken from
 * Eigen's unsupported GMRES for the Ritz values, which tell whether A lost the factorization's
 * inertia (see KrylovResult). Keeps 2 maxIterations + 1 vectors of b's size (the basis and its
 * preconditioned images, so that x needs no solve of its own).
 */
KrylovResult PreconditionedGmres(const SymmetricMatrix& a, LinearSolver& preconditioner,
  const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int maxIterations);
/** The same with any preconditioner: `apply` replaces its argument r by M^-1 r (false: failed).
 *  With stopBelowRitz, it stops as soon as a Ritz value's real part falls below it (from the
 *  third iteration on; KrylovResult::smallestRitz says so). */
KrylovResult PreconditionedGmres(const SymmetricMatrix& a,
  const std::function<bool(Eigen::VectorXd&)>& apply, const Eigen::VectorXd& b, Eigen::VectorXd& x,
  double tolerance, int maxIterations,
  double stopBelowRitz = -std::numeric_limits<double>::infinity());

/** Finalizes PETSc if a PETSc solver started it (programs: at the end, after every solver is
 *  gone, before MPI is finalized). */
void StopPetsc();

} // namespace foam

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FOAMVTK_LSAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define FOAMVTK_LSAN 1
#endif
#ifdef FOAMVTK_LSAN
#include <sanitizer/lsan_interface.h>
#endif

template <typename F>
void foam::WithoutLeakChecks(F&& f)
{
#ifdef FOAMVTK_LSAN
  __lsan_disable();
  f();
  __lsan_enable();
#else
  f();
#endif
}

#endif
