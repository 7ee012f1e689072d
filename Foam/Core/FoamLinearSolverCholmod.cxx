// The CHOLMOD back-end of FoamLinearSolver.h (built when SuiteSparse is found).
#include "FoamLinearSolver.h"

#ifdef FOAMVTK_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace foam
{

#ifdef FOAMVTK_HAVE_CHOLMOD
namespace
{
/** Below this (about 600 cells of the normal equations) the simplicial factorization beats the
 *  supernodal one: Debian's CHOLMOD starts CHOLMOD_OMP_NUM_THREADS (4) OpenMP threads per
 *  supernode, which costs more than the factorization itself on small systems (measured: the
 *  supernodal one is 1.25 times faster at 1,000 cells, the simplicial one 1.4 times at 300). */
constexpr Eigen::Index SupernodalUnknowns = 5000;

class CholmodSolver final : public LinearSolver
{
public:
  explicit CholmodSolver(MatrixKind kind)
    : Kind(kind)
  {
  }

  std::string Name() const override
  {
    return this->Kind == MatrixKind::Indefinite ? "CHOLMOD simplicial LDL^T (AMD ordering)"
      : (this->Supernodal ? "CHOLMOD supernodal Cholesky" : "CHOLMOD simplicial Cholesky");
  }

  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool) override
  {
    this->Supernodal = this->Kind == MatrixKind::PositiveDefinite && a.rows() >= SupernodalUnknowns;
    this->Factor.setMode(this->Kind == MatrixKind::Indefinite
        ? Eigen::CholmodLDLt
        : (this->Supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodSimplicialLLt));
    this->Factor.analyzePattern(a);
    if (this->Factor.info() != Eigen::Success)
    {
      this->Why = "CHOLMOD's analysis failed";
      return LinearStatus::Failed;
    }
    if (maxBytes > 0.0 && this->PredictedBytes() > maxBytes)
    {
      this->Why = "the factor would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
    return LinearStatus::Ok;
  }

  double PredictedBytes() const override { return this->Factor.FactorBytes(); }
  /** CHOLMOD's own count from its analysis (cholmod_common::fl). */
  double PredictedFlops() const override
  {
    return const_cast<Decomposition&>(this->Factor).cholmod().fl;
  }

  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    this->Factor.factorize(a);
    if (this->Factor.info() != Eigen::Success)
    {
      this->Why = this->Kind == MatrixKind::Indefinite ? "CHOLMOD's LDL^T met a zero pivot"
                                                       : "the matrix is not positive definite";
      return this->Kind == MatrixKind::Indefinite ? LinearStatus::Failed
                                                  : LinearStatus::NotPositiveDefinite;
    }
    this->Negative = this->Kind == MatrixKind::Indefinite ? this->Factor.NegativePivots() : 0;
    return LinearStatus::Ok;
  }

  int NegativeEigenvalues() const override { return this->Negative; }

  bool Solve(Eigen::VectorXd& x) override
  {
    x = this->Factor.solve(x);
    return this->Factor.info() == Eigen::Success && x.allFinite();
  }

private:
  struct Decomposition : Eigen::CholmodDecomposition<SymmetricMatrix, Eigen::Lower>
  {
    /** Bytes of the analysed factor: its values and row indices (supernodal: as allocated). */
    double FactorBytes() const
    {
      const cholmod_factor* f = this->m_cholmodFactor;
      if (!f)
      {
        return 0.0;
      }
      if (f->is_super)
      {
        return 8.0 * static_cast<double>(f->xsize) + 8.0 * static_cast<double>(f->ssize);
      }
      return 12.0 * const_cast<Decomposition*>(this)->cholmod().lnz;
    }
    /** LDL^T: the negative entries of D, the first entry of each column of the factor. */
    int NegativePivots() const
    {
      const cholmod_factor* f = this->m_cholmodFactor;
      if (!f || f->is_super || f->is_ll)
      {
        return -1;
      }
      const int* p = static_cast<const int*>(f->p);
      const double* x = static_cast<const double*>(f->x);
      int negative = 0;
      for (std::size_t j = 0; j < f->n; ++j)
      {
        negative += x[p[j]] < 0.0;
      }
      return negative;
    }
  };

  MatrixKind Kind;
  Decomposition Factor;
  bool Supernodal = false;
  int Negative = 0;
};
} // namespace

std::unique_ptr<LinearSolver> MakeCholmodSolver(MatrixKind kind)
{
  return std::make_unique<CholmodSolver>(kind);
}
#else
std::unique_ptr<LinearSolver> MakeCholmodSolver(MatrixKind)
{
  return nullptr;
}
#endif

} // namespace foam
