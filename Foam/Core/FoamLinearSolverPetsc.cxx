// The PETSc back-end of FoamLinearSolver.h: Krylov solvers (KSP) with PETSc's preconditioners
// (built when Debian's petsc-dev is found).
#include "FoamLinearSolver.h"

#ifdef FOAMVTK_HAVE_PETSC
#include <petscksp.h>
#endif

#include <cstdlib>
#include <string>
#include <vector>

namespace foam
{

#ifdef FOAMVTK_HAVE_PETSC
namespace
{
bool distributedSolves = false;

/** Starts PETSc once per process (it reads PETSC_OPTIONS; MPI as a singleton if no launcher
 *  started it); errors come back as codes, never printed or fatal. */
bool StartPetsc(std::string& why)
{
  PetscBool started = PETSC_FALSE;
  PetscInitialized(&started);
  if (started)
  {
    return true;
  }
  // Our own handlers: PETSc's would print its error stack and abort on a signal.
  PetscErrorCode code = 0;
  WithoutLeakChecks([&]() { code = PetscInitializeNoArguments(); });
  if (code != 0)
  {
    why = "PETSc did not start";
    return false;
  }
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  PetscPopSignalHandler();
  return true;
}

std::string Reason(KSPConvergedReason r)
{
  return KSPConvergedReasons[r];
}

class PetscSolver final : public LinearSolver
{
public:
  explicit PetscSolver(MatrixKind kind)
    : Kind(kind)
  {
  }
  ~PetscSolver() override { this->Free(); }
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  bool Start()
  {
    if (!StartPetsc(this->Why))
    {
      return false;
    }
    this->Comm = distributedSolves ? PETSC_COMM_WORLD : PETSC_COMM_SELF;
    return true;
  }

  std::string Name() const override
  {
    if (!this->Ksp)
    {
      return "PETSc KSP";
    }
    KSPType k = nullptr;
    PCType p = nullptr;
    PC pc = nullptr;
    KSPGetType(this->Ksp, &k);
    KSPGetPC(this->Ksp, &pc);
    PCGetType(pc, &p);
    std::string name = std::string("PETSc KSP ") + (k ? k : "?") + " with PC " + (p ? p : "?");
    // After a factorization by MUMPS: the ordering its analysis used (INFOG(7)).
    PetscInt ordering = -1;
    Mat f = this->MumpsFactor();
    if (f && MatMumpsGetInfog(f, 7, &ordering) == 0 && ordering >= 0)
    {
      static const char* const names[] = { "AMD", "given", "AMF", "SCOTCH", "PORD", "METIS", "QAMD" };
      name += " (MUMPS, " + (ordering <= 6 ? std::string(names[ordering]) : std::to_string(ordering)) +
        " ordering)";
    }
    return name;
  }

  void SetSaddlePointBlocks(int primal) override { this->Primal = primal; }

  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool) override
  {
    this->Free();
    const int n = static_cast<int>(a.cols());
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    this->N = n;
    MPI_Comm_size(this->Comm, &this->Ranks);
    MPI_Comm_rank(this->Comm, &this->Rank);
    if (KSPCreate(this->Comm, &this->Ksp) != 0)
    {
      this->Why = "PETSc could not make the solver";
      return LinearStatus::Failed;
    }
    this->Configure();
    PC pc = nullptr;
    KSPGetPC(this->Ksp, &pc);
    PetscBool cholesky = PETSC_FALSE;
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCCHOLESKY, &cholesky);
    if (cholesky)
    {
      // A Cholesky (LDL^T) factor takes the upper triangle (SBAIJ, which gives the inertia): our
      // lower triangle's columns are its rows, and its values are given as they are.
      this->RowStart.assign(outer, outer + n + 1);
      this->ColumnIndex.assign(inner, inner + outer[n]);
      this->Values.clear();
      this->Lower.clear();
      this->Upper.clear();
    }
    else
    {
      this->Lower.assign(outer[n], 0);
      this->Upper.assign(outer[n], -1);
      // The full symmetric matrix in compressed rows (AIJ), columns ascending in each row: row r
      // gets (r, c) of column c < r as the loop over columns reaches c, then its own column's
      // entries (rows r and below, mirrored).
      std::vector<PetscInt> count(n + 1, 0);
      for (int c = 0; c < n; ++c)
      {
        for (int p = outer[c]; p < outer[c + 1]; ++p)
        {
          ++count[c + 1];
          if (inner[p] != c)
          {
            ++count[inner[p] + 1];
          }
        }
      }
      this->RowStart.assign(n + 1, 0);
      for (int i = 0; i < n; ++i)
      {
        this->RowStart[i + 1] = this->RowStart[i] + count[i + 1];
      }
      this->ColumnIndex.assign(this->RowStart[n], 0);
      this->Values.assign(this->RowStart[n], 0.0);
      std::vector<PetscInt> fill(this->RowStart.begin(), this->RowStart.end() - 1);
      for (int c = 0; c < n; ++c)
      {
        for (int p = outer[c]; p < outer[c + 1]; ++p)
        {
          const int r = inner[p];
          // (c, r) in row c (its own column's entry, mirrored when r > c).
          this->ColumnIndex[fill[c]] = r;
          this->Lower[p] = static_cast<int>(fill[c]++);
          if (r != c)
          {
            this->ColumnIndex[fill[r]] = c;
            this->Upper[p] = static_cast<int>(fill[r]++);
          }
        }
      }
    }
    const PetscInt nnz = this->RowStart[n];
    // Every rank holds the whole system (the Newton iteration runs on each, the same); each gives
    // PETSc its block of rows, [First, Last).
    this->First = static_cast<PetscInt>(static_cast<long long>(n) * this->Rank / this->Ranks);
    this->Last = static_cast<PetscInt>(static_cast<long long>(n) * (this->Rank + 1) / this->Ranks);
    const PetscInt local = this->Last - this->First;
    std::vector<PetscInt> diagonal(local, 0), offDiagonal(local, 0);
    for (PetscInt r = this->First; r < this->Last; ++r)
    {
      for (PetscInt p = this->RowStart[r]; p < this->RowStart[r + 1]; ++p)
      {
        const PetscInt c = this->ColumnIndex[p];
        ++(c >= this->First && c < this->Last ? diagonal : offDiagonal)[r - this->First];
      }
    }
    if (MatCreate(this->Comm, &this->A) != 0 ||
      MatSetSizes(this->A, local, local, n, n) != 0 ||
      MatSetType(this->A, cholesky ? MATSBAIJ : MATAIJ) != 0 ||
      MatXAIJSetPreallocation(this->A, 1, diagonal.data(), offDiagonal.data(), diagonal.data(),
        offDiagonal.data()) != 0 ||
      MatCreateVecs(this->A, &this->X, &this->B) != 0 ||
      VecScatterCreateToAll(this->X, &this->Gather, &this->Whole) != 0)
    {
      this->Why = "PETSc could not make the matrix";
      return LinearStatus::Failed;
    }
    MatSetOption(this->A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE);
    if (cholesky)
    {
      MatSetOption(this->A, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE);
    }
    this->Cholesky = cholesky;
    // Known before the preconditioner is built: the matrix (once or twice the lower triangle) and a
    // Krylov basis of 40 vectors. A factor's memory is not predicted (MUMPS through PETSc
    // analyses at the first factorization): --max-memory bounds only this.
    const double bytes = 12.0 * static_cast<double>(nnz) + 8.0 * n * 40.0;
    if (maxBytes > 0.0 && bytes > maxBytes)
    {
      this->Why = "PETSc's matrix and Krylov basis would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
    this->Bytes = bytes;
    return LinearStatus::Ok;
  }

  double PredictedBytes() const override { return this->Bytes; }

  /** RINFOG(1) of PETSc's MUMPS, known after the first factorization (PETSc analyses there). */
  double PredictedFlops() const override
  {
    PetscReal flops = -1.0;
    Mat f = this->MumpsFactor();
    return f && MatMumpsGetRinfog(f, 1, &flops) == 0 ? static_cast<double>(flops) : -1.0;
  }

  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    if (!this->A)
    {
      this->Why = "PETSc: factorize before analyse";
      return LinearStatus::Failed;
    }
    const double* v = a.valuePtr();
    // The upper triangle (Cholesky) is a's own values; the full matrix (AIJ) is filled from them.
    for (std::size_t p = 0; p < this->Lower.size(); ++p)
    {
      this->Values[this->Lower[p]] = v[p];
      if (this->Upper[p] >= 0)
      {
        this->Values[this->Upper[p]] = v[p];
      }
    }
    const double* values = this->Cholesky ? v : this->Values.data();
    for (PetscInt r = this->First; r < this->Last; ++r)
    {
      const PetscInt p = this->RowStart[r];
      if (MatSetValues(this->A, 1, &r, this->RowStart[r + 1] - p, this->ColumnIndex.data() + p,
            values + p, INSERT_VALUES) != 0)
      {
        this->Why = "PETSc did not take the matrix";
        return LinearStatus::Failed;
      }
    }
    if (MatAssemblyBegin(this->A, MAT_FINAL_ASSEMBLY) != 0 ||
      MatAssemblyEnd(this->A, MAT_FINAL_ASSEMBLY) != 0 ||
      KSPSetOperators(this->Ksp, this->A, this->A) != 0)
    {
      this->Why = "PETSc did not take the matrix";
      return LinearStatus::Failed;
    }
    bool ordered = false; // our default ordering put in the options database for this set-up
    if (this->Cholesky && !this->Tuned)
    {
      // MUMPS as the default back-end uses it: AMF ordering (PETSc leaves MUMPS its automatic
      // choice, which on one rank is PORD: measured on the warm free 10,000-cell frame, its
      // analysis and first factorization 0.89 s against 0.25 s with AMF), unless the options
      // say otherwise; over several ranks the inertia only without ScaLAPACK at the root. The
      // ordering goes through the options database: PETSc 3.18 resets ICNTL(7) to its automatic
      // choice on one rank when it starts MUMPS, after a MatMumpsSetIcntl.
      PC pc = nullptr;
      Mat f = nullptr;
      KSPGetPC(this->Ksp, &pc);
      MatSolverType type = nullptr;
      if (PCFactorSetUpMatSolverType(pc) == 0 && PCFactorGetMatSolverType(pc, &type) == 0 && type &&
        std::string(type) == MATSOLVERMUMPS && PCFactorGetMatrix(pc, &f) == 0)
      {
        // PETSc's MUMPS reads its options (-mat_mumps_...) with the factor's prefix: ours, as
        // the KSP's (PETSc 3.18 leaves it empty).
        MatSetOptionsPrefix(f, "foam_");
        PetscBool given = PETSC_FALSE;
        PetscOptionsHasName(nullptr, "foam_", "-mat_mumps_icntl_7", &given);
        ordered = !given && PetscOptionsSetValue(nullptr, "-foam_mat_mumps_icntl_7", "2") == 0;
        if (this->Ranks > 1)
        {
          MatMumpsSetIcntl(f, 13, 1);
        }
      }
      this->Tuned = true;
    }
    const PetscErrorCode setUp = KSPSetUp(this->Ksp);
    if (ordered)
    {
      PetscOptionsClearValue(nullptr, "-foam_mat_mumps_icntl_7");
    }
    this->Factored = setUp == 0;
    if (setUp != 0)
    {
      this->Why = "PETSc's preconditioner failed on this matrix";
      return LinearStatus::Failed;
    }
    PC pc = nullptr;
    KSPGetPC(this->Ksp, &pc);
    PCFailedReason failed = PC_NOERROR;
    PCGetFailedReason(pc, &failed);
    if (failed != PC_NOERROR)
    {
      this->Why = std::string("PETSc's preconditioner failed: ") + PCFailedReasons[failed];
      return failed == PC_FACTOR_OUTMEMORY ? LinearStatus::TooLarge : LinearStatus::Failed;
    }
    // The factor is LDL^T of a symmetric matrix: a positive definite solver checks its inertia.
    if (this->Kind == MatrixKind::PositiveDefinite && this->NegativeEigenvalues() > 0)
    {
      this->Why = "the matrix is not positive definite";
      return LinearStatus::NotPositiveDefinite;
    }
    return LinearStatus::Ok;
  }

  int NegativeEigenvalues() const override
  {
    // Only a factorization knows the inertia: PC cholesky (e.g. with MUMPS) tells it.
    Mat f = this->CholeskyFactor();
    PetscInt negative = 0;
    // Only the negative count: the zero and positive ones need MUMPS's null-pivot detection.
    if (!f || MatGetInertia(f, &negative, nullptr, nullptr) != 0)
    {
      return -1;
    }
    return static_cast<int>(negative);
  }

  bool Solve(Eigen::VectorXd& x) override
  {
    if (!this->Ksp || x.size() != this->N)
    {
      this->Why = "PETSc: solve before factorize";
      return false;
    }
    PetscScalar* rhs = nullptr;
    VecGetArray(this->B, &rhs);
    for (PetscInt i = this->First; i < this->Last; ++i)
    {
      rhs[i - this->First] = x[i];
    }
    VecRestoreArray(this->B, &rhs);
    if (KSPSolve(this->Ksp, this->B, this->X) != 0)
    {
      this->Why = "PETSc's Krylov solve failed";
      return false;
    }
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    KSPGetConvergedReason(this->Ksp, &reason);
    PetscInt iterations = 0;
    KSPGetIterationNumber(this->Ksp, &iterations);
    if (reason < 0)
    {
      this->Why = "PETSc's Krylov solve did not converge (" + Reason(reason) + " after " +
        std::to_string(iterations) + " iterations)";
      return false;
    }
    // Every rank gets the whole step (the same bits on each).
    if (VecScatterBegin(this->Gather, this->X, this->Whole, INSERT_VALUES, SCATTER_FORWARD) != 0 ||
      VecScatterEnd(this->Gather, this->X, this->Whole, INSERT_VALUES, SCATTER_FORWARD) != 0)
    {
      this->Why = "PETSc could not gather the solution";
      return false;
    }
    const PetscScalar* y = nullptr;
    VecGetArrayRead(this->Whole, &y);
    for (int i = 0; i < this->N; ++i)
    {
      x[i] = y[i];
    }
    VecRestoreArrayRead(this->Whole, &y);
    return true;
  }

  /** Frees the solver, the matrix, its factor (PETSc's MUMPS instance) and our copies of the
   *  pattern; the next Analyse makes them again (collective over the ranks, as every call). */
  void Release() override
  {
    this->Free();
    std::vector<PetscInt>().swap(this->RowStart);
    std::vector<PetscInt>().swap(this->ColumnIndex);
    std::vector<PetscScalar>().swap(this->Values);
    std::vector<int>().swap(this->Lower);
    std::vector<int>().swap(this->Upper);
    this->Bytes = 0.0;
  }

private:
  /** The defaults (see FoamLinearSolver.h), then PETSc's options database (prefix foam_: e.g.
   *  PETSC_OPTIONS="-foam_ksp_type gmres -foam_pc_type ..."), which wins. */
  void Configure()
  {
    PC pc = nullptr;
    KSPGetPC(this->Ksp, &pc);
    KSPSetOptionsPrefix(this->Ksp, "foam_");
    KSPSetTolerances(this->Ksp, 1e-10, 1e-50, PETSC_DEFAULT, 2000);
    KSPSetType(this->Ksp, KSPPREONLY);
    PCSetType(pc, PCCHOLESKY);
    PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
    KSPSetFromOptions(this->Ksp);
    // A field split asked for in the options gets the saddle point's two blocks (on one rank).
    PetscBool split = PETSC_FALSE;
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCFIELDSPLIT, &split);
    if (split && this->Ranks == 1 && this->Primal > 0 && this->Primal < this->N)
    {
      IS primal = nullptr, multipliers = nullptr;
      ISCreateStride(PETSC_COMM_SELF, this->Primal, 0, 1, &primal);
      ISCreateStride(PETSC_COMM_SELF, this->N - this->Primal, this->Primal, 1, &multipliers);
      PCFieldSplitSetIS(pc, "y", primal);
      PCFieldSplitSetIS(pc, "w", multipliers);
      ISDestroy(&primal);
      ISDestroy(&multipliers);
    }
  }

  /** The factor matrix of the last set-up when the preconditioner is PC cholesky (else null). */
  Mat CholeskyFactor() const
  {
    PC pc = nullptr;
    PetscBool factor = PETSC_FALSE;
    Mat f = nullptr;
    if (!this->Factored || KSPGetPC(this->Ksp, &pc) != 0 ||
      PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCCHOLESKY, &factor) != 0 || !factor ||
      PCFactorGetMatrix(pc, &f) != 0)
    {
      return nullptr;
    }
    return f;
  }
  /** CholeskyFactor when the factorization is MUMPS's (else null). */
  Mat MumpsFactor() const
  {
    Mat f = this->CholeskyFactor();
    PC pc = nullptr;
    MatSolverType type = nullptr;
    if (!f || KSPGetPC(this->Ksp, &pc) != 0 || PCFactorGetMatSolverType(pc, &type) != 0 || !type ||
      std::string(type) != MATSOLVERMUMPS)
    {
      return nullptr;
    }
    return f;
  }

  void Free()
  {
    if (this->Ksp)
    {
      KSPDestroy(&this->Ksp);
    }
    if (this->A)
    {
      MatDestroy(&this->A);
    }
    if (this->B)
    {
      VecDestroy(&this->B);
    }
    if (this->X)
    {
      VecDestroy(&this->X);
    }
    if (this->Whole)
    {
      VecDestroy(&this->Whole);
    }
    if (this->Gather)
    {
      VecScatterDestroy(&this->Gather);
    }
    this->Tuned = false;
    this->Factored = false;
  }

  MatrixKind Kind;
  int Primal = -1;
  int N = 0;
  double Bytes = 0.0;
  Mat A = nullptr;
  Vec B = nullptr, X = nullptr, Whole = nullptr;
  VecScatter Gather = nullptr;
  MPI_Comm Comm = MPI_COMM_SELF;
  int Rank = 0, Ranks = 1;
  PetscInt First = 0, Last = 0;
  bool Cholesky = false, Tuned = false;
  bool Factored = false; ///< KSPSetUp has made the preconditioner (a factorization's analysis is known)
  KSP Ksp = nullptr;
  std::vector<PetscInt> RowStart, ColumnIndex;
  std::vector<PetscScalar> Values;
  std::vector<int> Lower, Upper; ///< AIJ: the slots of each lower-triangle entry (-1: none above)
};
} // namespace

std::unique_ptr<LinearSolver> MakePetscSolver(MatrixKind kind)
{
  auto s = std::make_unique<PetscSolver>(kind);
  if (!s->Start())
  {
    return nullptr;
  }
  return s;
}

bool PetscBuilt()
{
  return true;
}

void SetPetscDistributed(bool distributed)
{
  distributedSolves = distributed;
}

void StopPetsc()
{
  PetscBool started = PETSC_FALSE, stopped = PETSC_FALSE;
  PetscInitialized(&started);
  PetscFinalized(&stopped);
  if (started && !stopped)
  {
    WithoutLeakChecks([]() { PetscFinalize(); });
  }
}
#else
std::unique_ptr<LinearSolver> MakePetscSolver(MatrixKind)
{
  return nullptr;
}

bool PetscBuilt()
{
  return false;
}

void SetPetscDistributed(bool) {}

void StopPetsc() {}
#endif

} // namespace foam
