#include "FoamLinearSolver.h"

#include <Eigen/SparseCholesky>

#include <cmath>

namespace foam
{

const char* LinearBackendName(LinearBackend b)
{
  switch (b)
  {
    case LinearBackend::Auto:
      return "auto";
    case LinearBackend::Mumps:
      return "mumps";
    case LinearBackend::Cholmod:
      return "cholmod";
    case LinearBackend::Eigen:
      return "eigen";
    case LinearBackend::Petsc:
      return "petsc";
  }
  return "?";
}

bool ParseLinearBackend(const std::string& text, LinearBackend& out)
{
  for (LinearBackend b : { LinearBackend::Auto, LinearBackend::Mumps, LinearBackend::Cholmod,
         LinearBackend::Eigen, LinearBackend::Petsc })
  {
    if (text == LinearBackendName(b))
    {
      out = b;
      return true;
    }
  }
  return false;
}

bool LinearBackendAvailable(LinearBackend b)
{
  switch (b)
  {
    case LinearBackend::Mumps:
      return MakeMumpsSolver(MatrixKind::Indefinite) != nullptr;
    case LinearBackend::Cholmod:
      return MakeCholmodSolver(MatrixKind::PositiveDefinite) != nullptr;
    case LinearBackend::Petsc:
      return PetscBuilt();
    default:
      return true;
  }
}

std::unique_ptr<LinearSolver> MakeLinearSolver(
  MatrixKind kind, LinearBackend backend, std::string* why)
{
  std::unique_ptr<LinearSolver> s;
  switch (backend)
  {
    case LinearBackend::Auto:
      s = kind == MatrixKind::Indefinite ? MakeMumpsSolver(kind) : MakeCholmodSolver(kind);
      if (!s && kind == MatrixKind::Indefinite)
      {
        s = MakeCholmodSolver(kind);
      }
      if (!s)
      {
        s = MakeEigenSolver(kind);
      }
      break;
    case LinearBackend::Mumps:
      s = MakeMumpsSolver(kind);
      break;
    case LinearBackend::Cholmod:
      s = MakeCholmodSolver(kind);
      break;
    case LinearBackend::Eigen:
      s = MakeEigenSolver(kind);
      break;
    case LinearBackend::Petsc:
      s = MakePetscSolver(kind);
      break;
  }
  if (!s && why)
  {
    *why = std::string("the linear solver '") + LinearBackendName(backend) +
      "' is not built into this FoamVTK";
  }
  return s;
}

namespace
{
/** Eigen's simplicial LDL^T: positive definite or quasi-definite matrices (no pivoting). */
class EigenSolver final : public LinearSolver
{
public:
  explicit EigenSolver(MatrixKind kind)
    : Kind(kind)
  {
  }
  std::string Name() const override { return "Eigen SimplicialLDLT (AMD ordering)"; }
  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool) override
  {
    this->Ldlt.analyzePattern(a);
    // The simplicial factor's column counts are known after the analysis: 12 bytes an entry.
    const auto& counts = this->Ldlt.matrixL().nestedExpression().outerIndexPtr();
    this->Bytes = counts ? 12.0 * static_cast<double>(counts[a.cols()]) + 16.0 * a.cols() : 0.0;
    if (maxBytes > 0.0 && this->Bytes > maxBytes)
    {
      this->Why = "the factor would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
    return LinearStatus::Ok;
  }
  double PredictedBytes() const override { return this->Bytes; }
  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    this->Ldlt.factorize(a);
    if (this->Ldlt.info() != Eigen::Success)
    {
      this->Why = "Eigen's LDL^T met a zero pivot";
      return LinearStatus::Failed;
    }
    const Eigen::VectorXd d = this->Ldlt.vectorD();
    this->Negative = 0;
    for (Eigen::Index i = 0; i < d.size(); ++i)
    {
      this->Negative += d[i] < 0.0;
    }
    if (this->Kind == MatrixKind::PositiveDefinite && this->Negative > 0)
    {
      this->Why = "the matrix is not positive definite";
      return LinearStatus::NotPositiveDefinite;
    }
    return LinearStatus::Ok;
  }
  int NegativeEigenvalues() const override { return this->Negative; }
  bool Solve(Eigen::VectorXd& x) override
  {
    x = this->Ldlt.solve(x);
    return x.allFinite();
  }

private:
  MatrixKind Kind;
  Eigen::SimplicialLDLT<SymmetricMatrix, Eigen::Lower> Ldlt;
  double Bytes = 0.0;
  int Negative = 0;
};
} // namespace

std::unique_ptr<LinearSolver> MakeEigenSolver(MatrixKind kind)
{
  return std::make_unique<EigenSolver>(kind);
}

} // namespace foam
