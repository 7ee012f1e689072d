// The MUMPS back-end of FoamLinearSolver.h (built when Debian's sequential MUMPS is found).
#include "FoamLinearSolver.h"

#ifdef FOAMVTK_HAVE_MUMPS
#include <dmumps_c.h>
#include <smumps_c.h>
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace foam
{

#ifdef FOAMVTK_HAVE_MUMPS
namespace
{
/** ICNTL(7): AMF. Measured on saddle-point systems of 9,000 and 100,000 cells (one core): AMF's
 *  factor needs 5.5e8 and 2.8e10 flops, AMD's 7.5e8 and 3.4e10, SCOTCH's and PORD's 6.4e8 and
 *  2.4e10, but their analysis takes 6 to 10 times as long (0.35-0.6 s and 5-7.5 s, against 0.06
 *  and 1.0 s), and the analysis is repeated after every change of topology. */
constexpr int Ordering = 2;
/** QAMD: approximate minimum degree that detects quasi-dense rows. A cell of very many sides
 *  makes its area row dense; AMF then spends most of the time ordering (measured: a cell of
 *  30,000 sides, 3 iterations 10.0 s with AMF, 5.6 s with QAMD; on a 10,000-cell Voronoi foam
 *  both the same within noise). */
constexpr int QuasiDenseOrdering = 6;

/** Whether a row of the symmetric pattern (lower triangle) couples more than 10 sqrt(n)
 *  unknowns (and more than 100). */
bool QuasiDense(const SymmetricMatrix& a)
{
  const int n = static_cast<int>(a.cols());
  std::vector<int> degree(n, 0);
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  for (int c = 0; c < n; ++c)
  {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
    {
      if (inner[p] != c)
      {
        ++degree[c];
        ++degree[inner[p]];
      }
    }
  }
  const int widest = n > 0 ? *std::max_element(degree.begin(), degree.end()) : 0;
  return widest > 100 && widest > 10.0 * std::sqrt(static_cast<double>(n));
}
/** `reals` doubles (uninitialized; null if not to be had). From HugePagesFrom bytes on, a map
 *  of their own, given back whole when freed (the foam command serves every other block from
 *  glibc's heap, which keeps what is freed inside it: foam.cxx), on 2 MiB boundaries and in
 *  transparent huge pages where the kernel gives them (Debian's default: on request, madvise):
 *  fewer page faults at the first factorization and fewer TLB misses in every one. Measured
 *  (one core, the same binary with either library, two runs each): the warm tiled 10^5-cell
 *  frame's first 8 iterations, 12 factorizations 25.5 / 23.9 -> 22.3 / 22.0 s, peak 1.113 ->
 *  1.117-1.121 GB; the warm periodic 10^4-cell frame's one factorization 0.215 -> 0.18 s. */
constexpr std::size_t HugePage = std::size_t(2) << 20;
constexpr std::size_t HugePagesFrom = 4 * HugePage;
/** Frees HugePageReals' blocks: `bytes` of a map (0: a block of malloc's). */
struct FreeReals
{
  std::size_t bytes = 0;
  void operator()(void* p) const
  {
    if (this->bytes > 0)
    {
      munmap(p, this->bytes);
    }
    else
    {
      std::free(p);
    }
  }
};
template <typename Real>
std::unique_ptr<Real[], FreeReals> HugePageReals(std::size_t reals)
{
  std::size_t bytes = reals * sizeof(Real);
  if (bytes < HugePagesFrom)
  {
    return std::unique_ptr<Real[], FreeReals>(static_cast<Real*>(std::malloc(bytes)));
  }
  bytes = (bytes + HugePage - 1) / HugePage * HugePage;
  // A map one huge page longer, cut to a 2 MiB boundary at both ends.
  void* mapped =
    mmap(nullptr, bytes + HugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED)
  {
    return std::unique_ptr<Real[], FreeReals>(nullptr);
  }
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(mapped);
  const std::uintptr_t start = (at + HugePage - 1) / HugePage * HugePage;
  if (start > at)
  {
    munmap(mapped, start - at);
  }
  munmap(reinterpret_cast<void*>(start + bytes), HugePage - (start - at));
  void* p = reinterpret_cast<void*>(start);
  madvise(p, bytes, MADV_HUGEPAGE); // advice only: refused, the pages are ordinary ones
  return std::unique_ptr<Real[], FreeReals>(static_cast<Real*>(p), FreeReals{ bytes });
}
/** KEEP(1), MUMPS's NEMIN (5 by default in Debian's 5.5.1): the analysis merges a node of the
 *  assembly tree that has fewer pivots into its parent. Our trees have about two pivots per
 *  node (42,864 nodes for the warm periodic 10,000-cell frame's 79,999 unknowns), so the cost
 *  per node, not the operations, bounds both the factorization and the solves. KEEP is
 *  MUMPS's internal array (this one read as NEMIN since MUMPS 4; the library is linked in
 *  statically, so its version is the one built against). Measured (one core, quiet, the same
 *  paths and energies to 1e-14):
 *  - warm periodic 10^4-cell frame: solve 0.81 -> 0.61-0.66 s (15 solves 0.30 -> 0.17 s, the
 *    factorization 0.18 -> 0.11-0.16 s, 7.6e8 -> 9.9e8 operations); 12: 0.60-0.62 s, 16: 0.68-0.72;
 *  - 10 periodic diffusion steps, 10^4 cells: 25.6 -> 20.6 s (113 factorizations 12.2 -> 9.3 s,
 *    203 solves 3.4 -> 1.9 s); 12: 22.0 s;
 *  - raw periodic 10^4-cell start: 15.2 -> 12.5 s (60 factorizations 7.6 -> 5.8 s);
 *  - warm tiled 10^5-cell frame, first 8 iterations (three runs against two): 12
 *    factorizations 22.5 -> 18.2-18.3 s (2.2e10 -> 2.45e10 operations), 12 solves 3.0 -> 1.8
 *    s, the process 44.0-44.5 -> 38.3-39.4 s, peak 1.116 -> 1.133-1.138 GB; 10: 21.7 s, 12: 21.6 s. */
constexpr int Amalgamation = 8;
/** Analyses that may keep an ordering before a fresh one is computed. */
constexpr int FreshOrderings = 8;

/** MUMPS's double-precision (DMUMPS) and single-precision (SMUMPS) interfaces. */
struct DoublePrecision
{
  using Struc = DMUMPS_STRUC_C;
  using Real = double;
  static void Call(Struc* id) { dmumps_c(id); }
};
struct SinglePrecision
{
  using Struc = SMUMPS_STRUC_C;
  using Real = float;
  static void Call(Struc* id) { smumps_c(id); }
};

template <typename Precision>
class MumpsSolver final : public LinearSolver
{
  using Real = typename Precision::Real;
  static constexpr bool Single = std::is_same_v<Real, float>;

public:
  explicit MumpsSolver(MatrixKind kind)
  {
    this->Id.comm_fortran = -987654; // MPI_COMM_WORLD of the sequential library's stub
    this->Id.par = 1;
    this->Id.sym = kind == MatrixKind::Indefinite ? 2 : 1;
    this->Id.job = -1;
    Precision::Call(&this->Id);
    this->Alive = this->Id.infog[0] >= 0;
    this->Quiet();
  }
  ~MumpsSolver() override
  {
    if (this->Alive)
    {
      this->Id.job = -2;
      Precision::Call(&this->Id);
    }
  }
  MumpsSolver(const MumpsSolver&) = delete;
  MumpsSolver& operator=(const MumpsSolver&) = delete;

  std::string Name() const override
  {
    return std::string(this->Id.sym == 2 ? "MUMPS LDL^T" : "MUMPS Cholesky") +
      (Single ? " in single precision" : "") + " (AMF ordering)";
  }

  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool reuseOrdering) override
  {
    if (!this->Alive)
    {
      this->Why = "MUMPS did not start";
      return LinearStatus::Failed;
    }
    const int n = static_cast<int>(a.cols());
    this->Give(a); // (with the values as they are: the analysis reads the pattern only)
    // The last ordering, when asked to keep it (the fill of a few T1 flips later is within a few
    // per cent), refreshed every FreshOrderings analyses. Measured: an analysis with the kept
    // ordering 0.77-0.80 s against 1.28 s fresh at 800,000 unknowns; at 80,000 no saving (0.036 s
    // either way: MUMPS's symbolic steps after the ordering cost as much as AMF there).
    const bool keep = reuseOrdering && this->Permutation.size() == static_cast<std::size_t>(n) &&
      this->Kept < FreshOrderings;
    this->Id.icntl[6] = keep ? 1 : (QuasiDense(a) ? QuasiDenseOrdering : Ordering);
    this->Id.perm_in = keep ? this->Permutation.data() : nullptr;
    this->Kept = keep ? this->Kept + 1 : 0;
    // No maximum-weight matching and no compressed ordering: the analysis sees the pattern only
    // (the values are not assembled yet), and the matching doubled its time (measured at 10,000
    // cells: 0.2 against 0.09 s) without a faster factorization.
    this->Id.icntl[5] = 0;
    this->Id.icntl[11] = 1;
    this->Id.keep[0] = Amalgamation;
    this->Id.job = 1;
    Precision::Call(&this->Id);
    this->Take();
    if (this->Id.infog[0] < 0)
    {
      this->Why = "MUMPS's analysis failed (INFOG(1) = " + std::to_string(this->Id.infog[0]) + ")";
      return LinearStatus::Failed;
    }
    this->Analysed = true;
    this->NonZeros = a.nonZeros();
    if (this->Id.sym_perm)
    {
      this->Permutation.assign(this->Id.sym_perm, this->Id.sym_perm + n);
    }
    if (maxBytes > 0.0 && this->PredictedBytes() > maxBytes)
    {
      this->Why = "the factor would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
    return LinearStatus::Ok;
  }

  /** MUMPS's estimates: INFOG(16), its in-core memory for the factorization in MB (rounded), and
   *  INFOG(3), the reals of the factor (negative: millions), whichever is larger. */
  double PredictedBytes() const override
  {
    if (!this->Analysed)
    {
      return 0.0;
    }
    const double reals = this->Id.infog[2] < 0 ? -1e6 * this->Id.infog[2] : this->Id.infog[2];
    return std::max(1e6 * static_cast<double>(this->Id.infog[15]), sizeof(Real) * reals);
  }

  /** RINFOG(1): MUMPS's estimate of the factorization's operations. */
  double PredictedFlops() const override
  {
    return this->Analysed ? static_cast<double>(this->Id.rinfog[0]) : -1.0;
  }

  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    if (!this->Analysed || a.nonZeros() != this->NonZeros)
    {
      this->Why = "MUMPS: factorization without a matching analysis";
      return LinearStatus::Failed;
    }
    this->Give(a);
    // (Taken back on every way out: MUMPS's solves do not read the matrix.)
    struct TakeBack
    {
      MumpsSolver* S;
      ~TakeBack() { this->S->Take(); }
    } const takeBack{ this };
    // More working space when the pivots delayed by two-by-two pivoting need it (INFOG(1) = -8,
    // -9: the estimate was too small).
    this->Id.icntl[13] = 30;
    // MUMPS's main workspace (S: the fronts, the factor, the stack of contribution blocks) is
    // ours and kept from one factorization to the next (WK_USER): MUMPS would allocate it
    // afresh for each, and the kernel map and clear every page of it again. Measured at
    // 800,000 unknowns (a 670 MB workspace, one core): 2.8-3.3 s -> 2.0-2.5 s a factorization;
    // at 80,000 no difference.
    double want = this->Id.info[7] < 0 ? -1e6 * this->Id.info[7] : this->Id.info[7];
    want *= 1.0 + this->Id.icntl[13] / 100.0;
    for (int attempt = 0; attempt < 4; ++attempt)
    {
      this->Provide(want);
      this->Id.job = 2;
      Precision::Call(&this->Id);
      const int info = this->Id.infog[0];
      if (info >= 0)
      {
        // SYM = 1 assumes a positive definite matrix and does not pivot: a negative pivot
        // (INFOG(12)) says the matrix was not.
        if (this->Id.sym == 1 && this->Id.infog[11] > 0)
        {
          this->Why = "the matrix is not positive definite";
          return LinearStatus::NotPositiveDefinite;
        }
        return LinearStatus::Ok;
      }
      if (info != -8 && info != -9 && info != -14 && info != -15 && info != -17 && info != -20)
      {
        break;
      }
      this->Id.icntl[13] *= 2;
      want *= 2.0;
    }
    const int info = this->Id.infog[0];
    if (info == -10)
    {
      this->Why = "MUMPS: the matrix is numerically singular";
    }
    else if (info == -13)
    {
      this->Why = "MUMPS: out of memory";
    }
    else
    {
      this->Why = "MUMPS's factorization failed (INFOG(1) = " + std::to_string(info) + ")";
    }
    return this->Id.sym == 1 && info == -10 ? LinearStatus::NotPositiveDefinite
                                            : LinearStatus::Failed;
  }

  /** INFOG(12): the negative pivots (two-by-two pivots counted by their eigenvalues). */
  int NegativeEigenvalues() const override { return this->Id.sym == 2 ? this->Id.infog[11] : 0; }

  bool Solve(Eigen::VectorXd& x) override
  {
    this->Id.nrhs = 1;
    this->Id.lrhs = static_cast<int>(x.size());
    if constexpr (Single)
    {
      this->Rhs.assign(x.data(), x.data() + x.size());
      this->Id.rhs = this->Rhs.data();
    }
    else
    {
      this->Id.rhs = x.data();
    }
    this->Id.job = 3;
    Precision::Call(&this->Id);
    if (this->Id.infog[0] < 0)
    {
      this->Why = "MUMPS's solve failed (INFOG(1) = " + std::to_string(this->Id.infog[0]) + ")";
      return false;
    }
    if constexpr (Single)
    {
      std::copy(this->Rhs.begin(), this->Rhs.end(), x.data());
    }
    return x.allFinite();
  }

  /** MUMPS's instance ended and started afresh (its factor and analysis go), the workspace and
   *  the copies of the matrix freed; the ordering stays (Permutation). */
  void Release() override
  {
    if (this->Alive)
    {
      const int sym = this->Id.sym;
      this->Id.job = -2;
      Precision::Call(&this->Id);
      this->Id = typename Precision::Struc{};
      this->Id.comm_fortran = -987654; // as in the constructor
      this->Id.par = 1;
      this->Id.sym = sym;
      this->Id.job = -1;
      Precision::Call(&this->Id);
      this->Alive = this->Id.infog[0] >= 0;
      this->Quiet();
    }
    this->Analysed = false;
    std::vector<Real>().swap(this->Rhs);
    this->Workspace.reset();
    this->WorkspaceSize = 0;
  }

private:
  /** a in MUMPS's coordinates (IRN, JCN, 1-based, and A in this precision), for one analysis
   *  or factorization: the lists are made for it and freed after it (Take), so that they are not
   *  held beside the factor (0.56 GiB at 10^6 cells). */
  void Give(const SymmetricMatrix& a)
  {
    const int n = static_cast<int>(a.cols());
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    this->Row.resize(outer[n]);
    this->Column.resize(outer[n]);
    for (int c = 0; c < n; ++c)
    {
      for (int p = outer[c]; p < outer[c + 1]; ++p)
      {
        this->Row[p] = inner[p] + 1;
        this->Column[p] = c + 1;
      }
    }
    this->Values.assign(a.valuePtr(), a.valuePtr() + outer[n]); // (converted in single)
    this->Id.n = n;
    this->Id.nnz = outer[n];
    this->Id.irn = this->Row.data();
    this->Id.jcn = this->Column.data();
    this->Id.a = this->Values.data();
  }
  void Take()
  {
    std::vector<int>().swap(this->Row);
    std::vector<int>().swap(this->Column);
    std::vector<Real>().swap(this->Values);
    this->Id.irn = nullptr;
    this->Id.jcn = nullptr;
    this->Id.a = nullptr;
  }

  /** At least `reals` of workspace for MUMPS (WK_USER), kept while it is large enough. Its
   *  size LWK_USER counts reals up to 10^9, and millions of reals (negative) above. */
  void Provide(double reals)
  {
    constexpr long long Million = 1000000;
    long long size = static_cast<long long>(std::ceil(std::max(reals, 1.0)));
    size = size <= 1000 * Million ? size : (size + Million - 1) / Million * Million;
    if (size > this->WorkspaceSize)
    {
      this->Workspace.reset(); // the old one first: both at once would double the peak
      // Not value-initialized: MUMPS writes before it reads, and touches the pages then.
      this->Workspace = HugePageReals<Real>(static_cast<std::size_t>(size));
      this->WorkspaceSize = this->Workspace ? size : 0;
    }
    if (!this->Workspace)
    {
      // Not to be had: MUMPS allocates its own (and says -13 if it cannot either).
      this->Id.wk_user = nullptr;
      this->Id.lwk_user = 0;
      return;
    }
    this->Id.wk_user = this->Workspace.get();
    this->Id.lwk_user = this->WorkspaceSize <= 1000 * Million
      ? static_cast<int>(this->WorkspaceSize)
      : -static_cast<int>(this->WorkspaceSize / Million);
  }
  void Quiet()
  {
    this->Id.icntl[0] = -1; // no error messages
    this->Id.icntl[1] = -1; // no diagnostics
    this->Id.icntl[2] = -1; // no global information
    this->Id.icntl[3] = 0;
  }

  typename Precision::Struc Id{};
  bool Alive = false;
  bool Analysed = false;
  std::vector<int> Row, Column; ///< during an analysis or a factorization (Give)
  std::vector<Real> Values;
  Eigen::Index NonZeros = 0;    ///< the analysed pattern's entries
  std::vector<Real> Rhs; ///< a single-precision solve's right-hand side
  std::vector<int> Permutation; ///< the last analysis's ordering (SYM_PERM, 1-based)
  int Kept = 0;                 ///< analyses since the last fresh ordering
  std::unique_ptr<Real[], FreeReals> Workspace; ///< MUMPS's S, kept (WK_USER; HugePageReals)
  long long WorkspaceSize = 0;         ///< its reals
};

} // namespace

std::unique_ptr<LinearSolver> MakeMumpsSolver(MatrixKind kind)
{
  return std::make_unique<MumpsSolver<DoublePrecision>>(kind);
}

std::unique_ptr<LinearSolver> MakeSingleMumpsSolver(MatrixKind kind)
{
  return std::make_unique<MumpsSolver<SinglePrecision>>(kind);
}
#else
std::unique_ptr<LinearSolver> MakeMumpsSolver(MatrixKind)
{
  return nullptr;
}
std::unique_ptr<LinearSolver> MakeSingleMumpsSolver(MatrixKind)
{
  return nullptr;
}
long long MumpsSingleColumnBlasCalls()
{
  return -1;
}
#endif

} // namespace foam
