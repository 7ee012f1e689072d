// The mumps-mixed back-end of FoamLinearSolver.h: MUMPS's factorization in single precision, its
// solves refined in double.
#include "FoamLinearSolver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace foam
{

namespace
{
/**
 * MUMPS's factorization in single precision, its solves refined in double: half the factor's
 * bytes, and faster (measured on saddle-point systems of 80,000 and 800,000 unknowns, the same
 * operations: SMUMPS 2.4 and 1.6 times faster than DMUMPS; README, "Ensembles and MPI").
 * - The factorized matrix has its primal diagonal raised by a floor, FloorShift times
 *   max(|a_ii|, 1e-3 mean): single precision cannot resolve the sign of a pivot much smaller
 *   than that (measured: at a shift of 1e-10 on a torus its inertia had one negative eigenvalue
 *   too many, the translations'), and the inertia is counted from this factorization. So
 *   eigenvalues between -FloorShift |a_ii| and 0 are not counted as negative.
 * - Each solve is refined against the matrix given (in double) until its normwise backward
 *   error |b - A x| / (|A| |x| + |b|) (infinity norms) is at most RefinedError (typically one or
 *   two steps: 1e-7, 1e-10, 1e-13). Where a step does not halve it (modes softer than the
 *   floor), GMRES with the single factor as its preconditioner goes on from there (at most
 *   KrylovSteps), and where that does not reach it either, or where the single factorization
 *   fails, the matrix is factorized in double after all (DMUMPS) and the solves of this
 *   factorization are double's (its double factor is dropped at the next Factorize).
 * - Precondition (a Krylov method's, e.g. the Newton's chord steps) is one single-precision
 *   solve, unrefined.
 */
class MixedSolver final : public LinearSolver
{
public:
  static constexpr double FloorShift = 1e-6;
  static constexpr double RefinedError = 1e-10;
  static constexpr int MaxRefinements = 10;
  static constexpr int KrylovSteps = 10;

  MixedSolver(MatrixKind kind, std::unique_ptr<LinearSolver> single)
    : Kind(kind)
    , Single(std::move(single))
  {
  }

  std::string Name() const override
  {
    // After a fall-back, until the next factorization: the double one's.
    return this->UseDouble && this->Double
      ? this->Double->Name() + " (single precision did not serve this matrix)"
      : this->Single->Name() + ", refined in double";
  }

  void SetSaddlePointBlocks(int primal) override { this->Primal = primal; }

  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool reuseOrdering) override
  {
    this->Double.reset();
    this->DoubleReady = false;
    const LinearStatus status = this->Single->Analyse(a, maxBytes, reuseOrdering);
    this->Why = this->Single->Message();
    return status;
  }

  double PredictedBytes() const override { return this->Single->PredictedBytes(); }
  double PredictedFlops() const override { return this->Single->PredictedFlops(); }

  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    this->A = a;
    this->UseDouble = false;
    this->DoubleReady = false;
    this->Double.reset(); // a fall-back's double factor is not kept beside the single one
    Eigen::VectorXd rows = Eigen::VectorXd::Zero(a.cols());
    std::vector<Eigen::Index> diagonal; // places of the floored diagonal entries in A's values
    const int floored = this->Primal > 0 ? this->Primal : static_cast<int>(a.cols());
    double mean = 0.0;
    for (int c = 0; c < this->A.outerSize(); ++c)
    {
      const Eigen::Index end = this->A.outerIndexPtr()[c + 1];
      for (Eigen::Index p = this->A.outerIndexPtr()[c]; p < end; ++p)
      {
        const int r = this->A.innerIndexPtr()[p];
        const double v = std::abs(this->A.valuePtr()[p]);
        rows[r] += v;
        if (r != c)
        {
          rows[c] += v;
        }
        else if (c < floored)
        {
          diagonal.push_back(p);
          mean += v;
        }
      }
    }
    this->Norm = a.cols() > 0 ? rows.maxCoeff() : 0.0;
    mean /= std::max<std::size_t>(diagonal.size(), 1);
    // The floor goes into A for the single factorization (which copies the values) and out again.
    double* value = this->A.valuePtr();
    std::vector<double> kept(diagonal.size());
    for (std::size_t k = 0; k < diagonal.size(); ++k)
    {
      kept[k] = value[diagonal[k]];
      value[diagonal[k]] += FloorShift * std::max(std::abs(kept[k]), 1e-3 * mean);
    }
    const LinearStatus status = this->Single->Factorize(this->A);
    for (std::size_t k = 0; k < diagonal.size(); ++k)
    {
      value[diagonal[k]] = kept[k];
    }
    this->Why = this->Single->Message();
    if (status != LinearStatus::Failed)
    {
      return status;
    }
    // Single precision failed (e.g. an entry beyond its range, 3.4e38): double's factorization,
    // its inertia and its solves.
    this->UseDouble = true;
    return this->FactorizeDouble();
  }

  void Release() override
  {
    this->Single->Release();
    this->Double.reset();
    this->DoubleReady = false;
    this->UseDouble = false;
    this->A = SymmetricMatrix();
  }

  int NegativeEigenvalues() const override
  {
    return this->UseDouble && this->Double ? this->Double->NegativeEigenvalues()
                                           : this->Single->NegativeEigenvalues();
  }

  bool Solve(Eigen::VectorXd& x) override
  {
    if (this->UseDouble)
    {
      return this->SolveInDouble(x);
    }
    const Eigen::VectorXd b = x;
    if (this->Single->Solve(x) && (this->Refine(b, x) || this->Krylov(b, x)))
    {
      return true;
    }
    // The single factor does not serve this matrix: double's from now on, until the next Factorize.
    this->UseDouble = true;
    x = b;
    return this->SolveInDouble(x);
  }

  /** One single-precision solve, unrefined (double's after a fall-back). */
  bool Precondition(Eigen::VectorXd& x) override
  {
    if (this->UseDouble)
    {
      return this->SolveInDouble(x);
    }
    if (!this->Single->Solve(x))
    {
      this->Why = this->Single->Message();
      return false;
    }
    return true;
  }

private:
  /** |b - A x| / (|A| |x| + |b|), and r = b - A x. */
  double BackwardError(const Eigen::VectorXd& b, const Eigen::VectorXd& x, Eigen::VectorXd& r) const
  {
    r = b - this->A.selfadjointView<Eigen::Lower>() * x;
    const double scale = this->Norm * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
    return scale > 0.0 ? r.lpNorm<Eigen::Infinity>() / scale : 0.0;
  }

  /** Iterative refinement of x; false when it stalls (x is then the last iterate). */
  bool Refine(const Eigen::VectorXd& b, Eigen::VectorXd& x)
  {
    Eigen::VectorXd r;
    double last = std::numeric_limits<double>::infinity();
    for (int step = 0; step <= MaxRefinements; ++step)
    {
      const double error = this->BackwardError(b, x, r);
      if (error <= RefinedError)
      {
        return true;
      }
      if (!std::isfinite(error) || error > 0.5 * last || step == MaxRefinements ||
        !this->Single->Solve(r))
      {
        return false;
      }
      last = error;
      x += r;
    }
    return false;
  }

  /** GMRES on the correction, preconditioned by the single factor. */
  bool Krylov(const Eigen::VectorXd& b, Eigen::VectorXd& x)
  {
    Eigen::VectorXd r;
    const double error = this->BackwardError(b, x, r);
    const double scale = this->Norm * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
    const double rNorm = r.norm();
    if (!std::isfinite(error) || !(rNorm > 0.0))
    {
      return std::isfinite(error);
    }
    Eigen::VectorXd d;
    const KrylovResult k = PreconditionedGmres(this->A,
      [this](Eigen::VectorXd& v) { return this->Single->Solve(v); }, r, d,
      std::clamp(0.5 * RefinedError * scale / rNorm, 1e-15, 0.5), KrylovSteps);
    if (!k.solved)
    {
      return false;
    }
    x += d;
    return this->BackwardError(b, x, r) <= RefinedError;
  }

  /** A's factorization in double (DMUMPS, analysed anew). */
  LinearStatus FactorizeDouble()
  {
    this->Double = MakeMumpsSolver(this->Kind);
    if (!this->Double)
    {
      this->Why = "MUMPS is not built in";
      return LinearStatus::Failed;
    }
    this->Double->SetSaddlePointBlocks(this->Primal);
    LinearStatus status = this->Double->Analyse(this->A, 0.0, false);
    if (status == LinearStatus::Ok)
    {
      status = this->Double->Factorize(this->A);
    }
    this->Why = this->Double->Message();
    this->DoubleReady = status == LinearStatus::Ok;
    return status;
  }

  bool SolveInDouble(Eigen::VectorXd& x)
  {
    if (!this->DoubleReady && this->FactorizeDouble() != LinearStatus::Ok)
    {
      return false;
    }
    if (!this->Double->Solve(x))
    {
      this->Why = this->Double->Message();
      return false;
    }
    return true;
  }

  MatrixKind Kind;
  std::unique_ptr<LinearSolver> Single;
  std::unique_ptr<LinearSolver> Double; ///< made at a fall-back, dropped at the next Factorize
  bool DoubleReady = false;             ///< Double holds the factorization of A
  bool UseDouble = false;               ///< this factorization's solves go to Double
  int Primal = 0;
  SymmetricMatrix A; ///< the matrix factorized (the solves' residuals), without the floor
  double Norm = 0.0; ///< its infinity norm
};
} // namespace

std::unique_ptr<LinearSolver> MakeMixedMumpsSolver(MatrixKind kind)
{
  std::unique_ptr<LinearSolver> single = MakeSingleMumpsSolver(kind);
  if (!single)
  {
    return nullptr;
  }
  return std::make_unique<MixedSolver>(kind, std::move(single));
}

} // namespace foam
