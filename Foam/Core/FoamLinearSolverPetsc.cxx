// The PETSc back-end of FoamLinearSolver.h: Krylov solvers (KSP) with PETSc's preconditioners
// (built when Debian's petsc-dev is found).
#include "FoamLinearSolver.h"

#ifdef FOAMVTK_HAVE_PETSC
#include <petscksp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace foam
{

#ifdef FOAMVTK_HAVE_PETSC
namespace
{
bool distributedSolves = false;
int iterativeBlockUnknowns = IterativeBlockUnknowns; // see SetIterativeBlockUnknowns
int iterativeOverlap = IterativeOverlap;             // see SetIterativeOverlap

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

/** LinearBackend::Iterative: GMRES's restart and its most iterations in one solve. */
constexpr int GmresRestart = 200;
constexpr int GmresIterations = 1000;
/** ... the relative residual it must reach in them where it misses the Newton's tolerance ... */
constexpr double IterativeAccept = 0.1;
/** ... and the bytes its basis may take (fewer vectors than GmresRestart beyond them). */
constexpr double KrylovBytes = 1073741824.0;
/** Where blocks in a breadth-first order of the unknowns cut fewer than this share of the
 *  couplings that blocks of consecutive unknowns cut, the numbering is not local and the
 *  blocks follow that order instead (measured on a grid saddle point with its unknowns
 *  shuffled: 22 Krylov iterations, 59 with blocks of consecutive unknowns, 9 in grid order). */
constexpr double ScatteredRatio = 0.5;

/** Puts name = value in PETSc's options database unless it is there; true if it was put (to
 *  be cleared once read, so that the user's options alone persist). */
bool DefaultOption(const char* name, const char* value)
{
  PetscBool given = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &given);
  return !given && PetscOptionsSetValue(nullptr, name, value) == 0;
}

class PetscSolver final : public LinearSolver
{
public:
  PetscSolver(MatrixKind kind, bool iterative)
    : Kind(kind)
    , IsIterative(iterative)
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
    PetscInt blocks = 0;
    PetscBool schwarz = PETSC_FALSE;
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCASM, &schwarz);
    if (schwarz && PCASMGetLocalSubdomains(pc, &blocks, nullptr, nullptr) == 0 && blocks > 0)
    {
      name += " (" + std::to_string(blocks) + (this->Ranks > 1 ? " blocks per rank)" : " blocks)");
    }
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
    this->Configure(maxBytes);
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
    // PETSc its block of rows, [First, Last) in PETSc's numbering of the unknowns (Order: ours of
    // each). Our own numbering, except for additive Schwarz: there its blocks, one after the
    // other, so that each rank owns the rows of its blocks.
    PetscBool schwarz = PETSC_FALSE;
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCASM, &schwarz);
    this->Order.resize(n);
    std::vector<PetscInt> starts; // Schwarz: where each block starts in PETSc's numbering
    int firstBlock = 0, lastBlock = 0; // ... this rank's blocks
    if (schwarz && this->IsIterative && !cholesky)
    {
      const std::vector<int> block = this->BlockOf(a);
      const int blocks = block.empty() ? 0 : 1 + *std::max_element(block.begin(), block.end());
      starts.assign(blocks + 1, 0);
      for (int b : block)
      {
        ++starts[b + 1];
      }
      for (int b = 0; b < blocks; ++b)
      {
        starts[b + 1] += starts[b];
      }
      std::vector<PetscInt> fill(starts.begin(), starts.end() - 1);
      for (int i = 0; i < n; ++i)
      {
        this->Order[fill[block[i]]++] = i;
      }
      firstBlock = static_cast<int>(static_cast<long long>(blocks) * this->Rank / this->Ranks);
      lastBlock = static_cast<int>(static_cast<long long>(blocks) * (this->Rank + 1) / this->Ranks);
      this->First = starts[firstBlock];
      this->Last = starts[lastBlock];
    }
    else
    {
      for (int i = 0; i < n; ++i)
      {
        this->Order[i] = i;
      }
      this->First = static_cast<PetscInt>(static_cast<long long>(n) * this->Rank / this->Ranks);
      this->Last =
        static_cast<PetscInt>(static_cast<long long>(n) * (this->Rank + 1) / this->Ranks);
    }
    std::vector<PetscInt> position(n); // PETSc's index of each of our unknowns
    for (int k = 0; k < n; ++k)
    {
      position[this->Order[k]] = k;
    }
    this->Column.resize(nnz);
    for (PetscInt p = 0; p < nnz; ++p)
    {
      this->Column[p] = position[this->ColumnIndex[p]];
    }
    const PetscInt local = this->Last - this->First;
    std::vector<PetscInt> diagonal(local, 0), offDiagonal(local, 0);
    for (PetscInt k = this->First; k < this->Last; ++k)
    {
      const PetscInt r = this->Order[k];
      for (PetscInt p = this->RowStart[r]; p < this->RowStart[r + 1]; ++p)
      {
        const PetscInt c = this->Column[p];
        ++(c >= this->First && c < this->Last ? diagonal : offDiagonal)[k - this->First];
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
    if (!starts.empty())
    {
      // This rank's blocks, before their overlap.
      std::vector<IS> sets;
      bool ok = true;
      for (int b = firstBlock; b < lastBlock && ok; ++b)
      {
        IS is = nullptr;
        ok = ISCreateStride(PETSC_COMM_SELF, starts[b + 1] - starts[b], starts[b], 1, &is) == 0;
        if (ok)
        {
          sets.push_back(is);
        }
      }
      // Given as the blocks without overlap (is_local), so that PCASM adds the overlap: blocks
      // given as its overlapping ones (is) it keeps as they are, whatever the overlap set.
      ok = ok && PCASMSetLocalSubdomains(
                   pc, static_cast<PetscInt>(sets.size()), nullptr, sets.data()) == 0;
      for (IS& is : sets)
      {
        ISDestroy(&is);
      }
      if (!ok)
      {
        this->Why = "PETSc could not make the additive Schwarz blocks";
        return LinearStatus::Failed;
      }
    }
    // Known before the preconditioner is built: the matrix (once or twice the lower triangle) and a
    // Krylov basis (40 vectors; GMRES's restart for the iterative back-end). A factor's memory
    // is not predicted (MUMPS through PETSc analyses at the first factorization), nor are the
    // blocks' factors: --max-memory bounds only this.
    PetscInt restart = 40;
    PetscBool gmres = PETSC_FALSE;
    PetscObjectTypeCompare(reinterpret_cast<PetscObject>(this->Ksp), KSPGMRES, &gmres);
    if (gmres)
    {
      KSPGMRESGetRestart(this->Ksp, &restart);
    }
    const double bytes = 12.0 * static_cast<double>(nnz) + 8.0 * n * (restart + 2.0);
    this->Bytes = bytes;
    if (maxBytes > 0.0 && bytes > maxBytes)
    {
      this->Why = "PETSc's matrix and Krylov basis would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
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
    for (PetscInt k = this->First; k < this->Last; ++k)
    {
      const PetscInt r = this->Order[k];
      const PetscInt p = this->RowStart[r];
      if (MatSetValues(this->A, 1, &k, this->RowStart[r + 1] - p, this->Column.data() + p,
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
        ordered = DefaultOption("-foam_mat_mumps_icntl_7", "2");
        if (this->Ranks > 1)
        {
          MatMumpsSetIcntl(f, 13, 1);
        }
      }
      this->Tuned = true;
    }
    // Iterative: each block factorized by MUMPS (LU: a block of the saddle point is indefinite,
    // and PETSc's own LU does not pivot), unless the options say otherwise.
    const bool subType = this->IsIterative && DefaultOption("-foam_sub_pc_type", "lu");
    const bool subSolver =
      this->IsIterative && DefaultOption("-foam_sub_pc_factor_mat_solver_type", "mumps");
    PetscErrorCode setUp = KSPSetUp(this->Ksp);
    if (setUp == 0 && this->IsIterative)
    {
      setUp = KSPSetUpOnBlocks(this->Ksp); // the blocks' factorizations, here and not in a solve
    }
    if (ordered)
    {
      PetscOptionsClearValue(nullptr, "-foam_mat_mumps_icntl_7");
    }
    if (subType)
    {
      PetscOptionsClearValue(nullptr, "-foam_sub_pc_type");
    }
    if (subSolver)
    {
      PetscOptionsClearValue(nullptr, "-foam_sub_pc_factor_mat_solver_type");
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

  bool Iterative() const override
  {
    // Before an analysis: as configured (the options may make either preonly or a Krylov one).
    KSPType k = nullptr;
    if (!this->Ksp || KSPGetType(this->Ksp, &k) != 0 || !k)
    {
      return this->IsIterative;
    }
    return std::string(k) != KSPPREONLY;
  }

  void SetSolveTolerance(double relative) override
  {
    if (this->Ksp && this->Iterative())
    {
      KSPSetTolerances(this->Ksp, relative, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT);
    }
  }

  long long KrylovIterations() const override { return this->Krylov; }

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
    for (PetscInt k = this->First; k < this->Last; ++k)
    {
      rhs[k - this->First] = x[this->Order[k]];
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
    this->Krylov += iterations;
    if (reason == KSP_DIVERGED_ITS && this->IsIterative)
    {
      // Short of its tolerance, a solve that has still cut the residual tenfold serves as an
      // inexact Newton step (right preconditioning: the norm is the true residual's).
      PetscReal norm = 0.0, b = 0.0;
      KSPGetResidualNorm(this->Ksp, &norm);
      VecNorm(this->B, NORM_2, &b);
      if (norm <= IterativeAccept * b)
      {
        reason = KSP_CONVERGED_ITS;
      }
    }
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
    for (int k = 0; k < this->N; ++k)
    {
      x[this->Order[k]] = y[k];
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
    std::vector<PetscInt>().swap(this->Column);
    std::vector<PetscInt>().swap(this->Order);
    std::vector<PetscScalar>().swap(this->Values);
    std::vector<int>().swap(this->Lower);
    std::vector<int>().swap(this->Upper);
    this->Bytes = 0.0;
  }

private:
  /** The defaults (see FoamLinearSolver.h), then PETSc's options database (prefix foam_: e.g.
   *  PETSC_OPTIONS="-foam_ksp_type gmres -foam_pc_type ..."), which wins. */
  void Configure(double maxBytes)
  {
    PC pc = nullptr;
    KSPGetPC(this->Ksp, &pc);
    KSPSetOptionsPrefix(this->Ksp, "foam_");
    if (this->IsIterative)
    {
      // GMRES preconditioned on the right, so that its tolerance is the true residual's.
      KSPSetTolerances(this->Ksp, 1e-10, 1e-50, PETSC_DEFAULT, GmresIterations);
      KSPSetType(this->Ksp, KSPGMRES);
      // Its basis within KrylovBytes and half the memory limit, with at least 30 vectors (8
      // million unknowns: 1.9 GB).
      const double basis = maxBytes > 0.0 ? std::min(KrylovBytes, 0.5 * maxBytes) : KrylovBytes;
      KSPGMRESSetRestart(this->Ksp,
        std::clamp(static_cast<int>(basis / (8.0 * this->N)), 30, GmresRestart));
      KSPSetPCSide(this->Ksp, PC_RIGHT);
      PCSetType(pc, PCASM);
      PCASMSetOverlap(pc, iterativeOverlap);
    }
    else
    {
      KSPSetTolerances(this->Ksp, 1e-10, 1e-50, PETSC_DEFAULT, 2000);
      KSPSetType(this->Ksp, KSPPREONLY);
      PCSetType(pc, PCCHOLESKY);
      PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
    }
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

  /**
   * Iterative: the additive-Schwarz block of each unknown (before the blocks' overlap), of
   * SetIterativeBlockUnknowns's size (at least one per rank; or -foam_pc_asm_blocks of them).
   * Consecutive primal unknowns (junctions and films follow the cells, which the generator
   * numbers along a Hilbert curve: see `foam generate --renumber` for other networks), and
   * each multiplier (a cell's area) in the block of most of its junctions.
   */
  std::vector<int> BlockOf(const SymmetricMatrix& a) const
  {
    const int n = static_cast<int>(a.cols());
    const int primal = this->Primal > 0 && this->Primal < n ? this->Primal : n;
    // The options' -foam_pc_asm_blocks (all ranks' blocks) wins over our block size.
    PetscInt given = 0;
    PetscBool set = PETSC_FALSE;
    PetscOptionsGetInt(nullptr, "foam_", "-pc_asm_blocks", &given, &set);
    const int blocks = std::min(primal, std::max(this->Ranks, set && given > 0
        ? static_cast<int>(given)
        : static_cast<int>(std::ceil(static_cast<double>(n) / iterativeBlockUnknowns))));
    std::vector<int> block(n, 0);
    for (int c = 0; c < primal; ++c)
    {
      block[c] = static_cast<int>(static_cast<long long>(c) * blocks / primal);
    }
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    auto cut = [&](const std::vector<int>& b) { // the primal couplings between two blocks
      long long between = 0;
      for (int c = 0; c < primal; ++c)
      {
        for (int p = outer[c]; p < outer[c + 1]; ++p)
        {
          between += inner[p] < primal && b[inner[p]] != b[c];
        }
      }
      return static_cast<double>(between);
    };
    if (blocks > 1)
    {
      // Where the numbering is not local (e.g. a network numbered at random), the blocks follow
      // a breadth-first order of the primal unknowns' graph instead (bands of the foam).
      std::vector<int> bands(block);
      const std::vector<int> order = BreadthFirst(a, primal);
      for (int k = 0; k < primal; ++k)
      {
        bands[order[k]] = static_cast<int>(static_cast<long long>(k) * blocks / primal);
      }
      if (cut(bands) < ScatteredRatio * cut(block))
      {
        block.swap(bands);
      }
    }
    // The votes of a multiplier's primal columns (its row in their lower-triangle columns).
    std::vector<std::vector<std::pair<int, int>>> votes(n - primal);
    for (int c = 0; c < primal; ++c)
    {
      for (int p = outer[c]; p < outer[c + 1]; ++p)
      {
        if (inner[p] >= primal)
        {
          auto& v = votes[inner[p] - primal];
          auto it = std::find_if(
            v.begin(), v.end(), [&](const auto& e) { return e.first == block[c]; });
          if (it == v.end())
          {
            v.emplace_back(block[c], 1);
          }
          else
          {
            ++it->second;
          }
        }
      }
    }
    for (int r = primal; r < n; ++r)
    {
      const auto& v = votes[r - primal];
      const auto best = std::max_element(v.begin(), v.end(),
        [](const auto& x, const auto& y) { return x.second < y.second; });
      // A multiplier with no primal entry (a held cell's) goes with its neighbour in numbering.
      block[r] = best != v.end() ? best->first : (r > primal ? block[r - 1] : 0);
    }
    return block;
  }

  /** The first `primal` unknowns in breadth-first order of the matrix's graph among them, from
   *  the far end of a first search (each further component after the last). */
  static std::vector<int> BreadthFirst(const SymmetricMatrix& a, int primal)
  {
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    std::vector<int> start(primal + 1, 0);
    for (int c = 0; c < primal; ++c)
    {
      for (int p = outer[c]; p < outer[c + 1]; ++p)
      {
        if (inner[p] != c && inner[p] < primal)
        {
          ++start[c + 1];
          ++start[inner[p] + 1];
        }
      }
    }
    for (int c = 0; c < primal; ++c)
    {
      start[c + 1] += start[c];
    }
    std::vector<int> next(start.begin(), start.end() - 1), neighbours(start[primal]);
    for (int c = 0; c < primal; ++c)
    {
      for (int p = outer[c]; p < outer[c + 1]; ++p)
      {
        if (inner[p] != c && inner[p] < primal)
        {
          neighbours[next[c]++] = inner[p];
          neighbours[next[inner[p]]++] = c;
        }
      }
    }
    std::vector<int> order, seen(primal, -1);
    order.reserve(primal);
    auto search = [&](int from, int mark) {
      const std::size_t first = order.size();
      order.push_back(from);
      seen[from] = mark;
      for (std::size_t k = first; k < order.size(); ++k)
      {
        for (int q = start[order[k]]; q < start[order[k] + 1]; ++q)
        {
          if (seen[neighbours[q]] != mark)
          {
            seen[neighbours[q]] = mark;
            order.push_back(neighbours[q]);
          }
        }
      }
      return first;
    };
    for (int v = 0; v < primal; ++v)
    {
      if (seen[v] < 0)
      {
        // A first search finds the far end; the order is the second one's, from there.
        const std::size_t first = search(v, 0);
        const int far = order.back();
        order.resize(first);
        search(far, 1);
      }
    }
    return order;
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
  bool IsIterative = false; ///< LinearBackend::Iterative's defaults (the options may change them)
  long long Krylov = 0; ///< KSP iterations of all solves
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
  std::vector<PetscInt> Column; ///< ColumnIndex in PETSc's numbering
  std::vector<PetscInt> Order;  ///< our unknown at each of PETSc's indices
  std::vector<PetscScalar> Values;
  std::vector<int> Lower, Upper; ///< AIJ: the slots of each lower-triangle entry (-1: none above)
};
} // namespace

std::unique_ptr<LinearSolver> MakePetscSolver(MatrixKind kind, bool iterative)
{
  auto s = std::make_unique<PetscSolver>(kind, iterative);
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

void SetIterativeOverlap(int rings)
{
  iterativeOverlap = std::max(rings, 0);
}

void SetIterativeBlockUnknowns(int unknowns)
{
  iterativeBlockUnknowns = std::max(1, unknowns);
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
std::unique_ptr<LinearSolver> MakePetscSolver(MatrixKind, bool)
{
  return nullptr;
}

bool PetscBuilt()
{
  return false;
}

void SetPetscDistributed(bool) {}

void SetIterativeBlockUnknowns(int) {}

void SetIterativeOverlap(int) {}

void StopPetsc() {}
#endif

} // namespace foam
