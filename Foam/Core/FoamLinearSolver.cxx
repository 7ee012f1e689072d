#include "FoamLinearSolver.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#ifdef FOAMVTK_HAVE_AMD
#include <amd.h>
#endif

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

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
    case LinearBackend::MumpsMixed:
      return "mumps-mixed";
    case LinearBackend::Iterative:
      return "iterative";
  }
  return "?";
}

bool ParseLinearBackend(const std::string& text, LinearBackend& out)
{
  for (LinearBackend b : { LinearBackend::Auto, LinearBackend::Mumps, LinearBackend::Cholmod,
         LinearBackend::Eigen, LinearBackend::Petsc, LinearBackend::MumpsMixed,
         LinearBackend::Iterative })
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
    case LinearBackend::MumpsMixed:
      return MakeMixedMumpsSolver(MatrixKind::Indefinite) != nullptr;
    case LinearBackend::Cholmod:
      return MakeCholmodSolver(MatrixKind::PositiveDefinite) != nullptr;
    case LinearBackend::Petsc:
    case LinearBackend::Iterative:
      return PetscBuilt();
    default:
      return true;
  }
}

namespace
{
using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

/** The fill-reducing ordering of a symmetric pattern given by one triangle: SuiteSparse's AMD
 *  where it is there (Eigen's own port of AMD took most of the analysis), else Eigen's. pinv
 *  in Eigen's sense: its k-th index is the unknown eliminated k-th. */
void FillReducingOrdering(const SymmetricMatrix& a, Permutation& pinv)
{
  const int n = static_cast<int>(a.cols());
#ifdef FOAMVTK_HAVE_AMD
  // AMD orders the pattern of A + A^T: one triangle is enough.
  pinv.resize(n);
  if (amd_order(n, a.outerIndexPtr(), a.innerIndexPtr(), pinv.indices().data(), nullptr, nullptr) < AMD_OK)
  {
    pinv.setIdentity(n);
  }
#else
  Eigen::AMDOrdering<int>()(a, pinv);
  if (pinv.size() != n)
  {
    pinv.setIdentity(n);
  }
#endif
}

/** Eigen's simplicial LDL^T of a matrix already ordered, given by its upper triangle: it is
 *  factorized as it is, without Eigen's copies (analyzePattern copies the matrix whole before
 *  any ordering, and the triangle again). */
struct PreorderedLdlt : Eigen::SimplicialLDLT<SymmetricMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>>
{
  void AnalysePreordered(const SymmetricMatrix& upper) { this->analyzePattern_preordered(upper, true); }
};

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
    FillReducingOrdering(a, this->Pinv);
    this->P = this->Pinv.inverse();
    this->Permute(a);
    this->Ldlt.AnalysePreordered(this->Permuted);
    // The simplicial factor's column counts are known after the analysis: 12 bytes an entry.
    const auto& counts = this->Ldlt.matrixL().nestedExpression().outerIndexPtr();
    this->Bytes = counts ? 12.0 * static_cast<double>(counts[a.cols()]) + 16.0 * a.cols() : 0.0;
    // The up-looking factorization's multiply-adds: a column of c entries below the diagonal
    // costs about c^2 of them.
    this->Flops = 0.0;
    for (Eigen::Index j = 0; counts && j < a.cols(); ++j)
    {
      const double c = static_cast<double>(counts[j + 1] - counts[j]);
      this->Flops += c * c;
    }
    if (maxBytes > 0.0 && this->Bytes > maxBytes)
    {
      this->Why = "the factor would exceed the memory limit";
      return LinearStatus::TooLarge;
    }
    return LinearStatus::Ok;
  }
  double PredictedBytes() const override { return this->Bytes; }
  double PredictedFlops() const override { return this->Flops; }
  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    this->Permute(a);
    this->Ldlt.factorize(this->Permuted);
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
    this->PivotRatio = d.size() > 0 ? d.cwiseAbs().minCoeff() / d.cwiseAbs().maxCoeff() : 1.0;
    if (this->Kind == MatrixKind::PositiveDefinite && this->Negative > 0)
    {
      this->Why = "the matrix is not positive definite";
      return LinearStatus::NotPositiveDefinite;
    }
    return LinearStatus::Ok;
  }
  int NegativeEigenvalues() const override { return this->Negative; }
  /** The smallest pivot's magnitude over the largest's, at the last factorization. */
  double SmallestPivotRatio() const { return this->PivotRatio; }
  bool Solve(Eigen::VectorXd& x) override
  {
    Eigen::VectorXd y = this->P * x;
    y = this->Ldlt.solve(y);
    x = this->Pinv * y;
    return x.allFinite();
  }

private:
  /** Permuted = the upper triangle of P A P^T, from A's lower triangle. */
  void Permute(const SymmetricMatrix& a)
  {
    this->Permuted.resize(a.rows(), a.cols());
    this->Permuted.selfadjointView<Eigen::Upper>() = a.selfadjointView<Eigen::Lower>().twistedBy(this->P);
  }

  MatrixKind Kind;
  Permutation P, Pinv;
  SymmetricMatrix Permuted;
  PreorderedLdlt Ldlt;
  double Bytes = 0.0;
  double Flops = 0.0;
  double PivotRatio = 1.0;
  int Negative = 0;
};

/**
 * Auto for indefinite matrices: Eigen's simplicial LDL^T where its factor is light, the
 * multifrontal back-end (MUMPS) where it is not. MUMPS's cost per factorization has a part that
 * grows with the unknowns whatever the fill (assembly and the index sorting of its many small
 * fronts) and a fast part for the operations; the simplicial factorization is all operations,
 * at a slower rate. Measured on 10,000-cell networks (80,000 unknowns, one core): free ones, of
 * 3.0e8 operations, factorize in 0.103 s with Eigen against 0.118 s with MUMPS and solve in 5
 * against 21 ms; periodic ones, of 8.1e8, in 0.25 s against 0.145 s. Eigen is chosen while its
 * predicted operations stay below LightFlopsPerUnknown per unknown (free 10,000-cell networks:
 * 3,700; periodic: 10,000). A choice of the multifrontal back-end holds for the next
 * FreshChoices analyses of about as many unknowns; Eigen's own analysis tells its operations at
 * every analysis.
 *
 * Eigen does not pivot, and near a singular matrix its inertia can be wrong (measured: a stable
 * 12-cell flower at the smallest shift, 9 negative eigenvalues too many). So MUMPS, which
 * pivots, makes again every factorization that fails, whose inertia is not a stable foam's (one
 * negative eigenvalue per constraint of SetSaddlePointBlocks) while a pivot is near zero
 * (TrustedPivotRatio), or whose solve has a normwise backward error above BackwardError; its
 * inertia is then the answer. A step is only ever taken with the inertia of a stable foam from
 * a factorization whose solve is accurate.
 *
 * Where Eigen predicts a factor above MixedBytes, the multifrontal back-end factorizes in single
 * precision and refines in double (mumps-mixed, FoamLinearSolverMixed.cxx): half the factor's
 * bytes and 13-20 % faster from 10^5 cells on (README). Its inertia is that of the matrix with
 * a floor of 1e-6 on the primal diagonal; checked against double's on 1,131 factorizations
 * (Figure-6 runs, periodic diffusion, raw free and periodic starts with their T1 flips, 10^5-cell
 * diffusion steps; 349 of them saddles), it was the same every time (README). Below MixedBytes
 * the factorizations stay in double, and so does the pivoting factorization that makes again one
 * of Eigen's. Each analysis with a fresh choice drops the back-end not chosen (its workspace)
 * and Eigen's analysis when Eigen is not chosen (its permuted copy of the matrix).
 *
 * From HeavyUnknowns unknowns on, the factor counts as heavy and above MixedBytes without
 * Eigen's analysis: at 8 million unknowns (the warm 10^6-cell frame) that analysis alone took
 * 14 s (the first iteration 71.7 s against mumps-mixed's 57.6 s), and a planar network's
 * factor is far beyond both limits there (its operations per unknown grow like the square root
 * of the unknowns: 3,700 for a free 10,000-cell network, 80,000 unknowns; 30,000 and 454 MB for
 * the tiled 10^5-cell frame, 800,000).
 */
class SizedSolver final : public LinearSolver
{
public:
  using Maker = std::function<std::unique_ptr<LinearSolver>()>;
  /** heavy: makeDouble's, in use until a choice; makeMixed may be empty (no single
   *  precision); mixedBytes and heavyUnknowns: see MixedBytes and HeavyUnknowns
   *  (FoamLinearSolver.h). */
  SizedSolver(std::unique_ptr<LinearSolver> heavy, Maker makeDouble, Maker makeMixed,
    double mixedBytes, double heavyUnknowns)
    : Light(std::make_unique<EigenSolver>(MatrixKind::Indefinite))
    , MakeDouble(std::move(makeDouble))
    , MakeMixed(std::move(makeMixed))
    , MixedBytesLimit(mixedBytes)
    , HeavyUnknownsLimit(heavyUnknowns)
    , Heavy(std::move(heavy))
  {
    this->Active = this->Light.get(); // asked before any analysis (e.g. by a solve that had none)
  }
  std::string Name() const override
  {
    if (this->IterativeChosen)
    {
      return "auto: " + this->Iter->Name() + " (a factor above the memory limit)";
    }
    return "auto: " + this->Light->Name() + " for light factors, else " + this->Heavy->Name();
  }
  void SetSaddlePointBlocks(int primal) override
  {
    this->Primal = primal;
    this->Heavy->SetSaddlePointBlocks(primal);
  }
  LinearStatus Analyse(const SymmetricMatrix& a, double maxBytes, bool reuseOrdering) override
  {
    const LinearStatus status = this->AnalyseDirect(a, maxBytes, reuseOrdering);
    this->IterativeChosen = false;
    this->RefusedBytes = -1.0;
    if (status != LinearStatus::TooLarge || !PetscBuilt())
    {
      return status;
    }
    // A factor above the memory limit: the iterative back-end, whose blocks are small.
    if (!this->Iter)
    {
      this->Iter = MakePetscSolver(MatrixKind::Indefinite, true);
    }
    if (!this->Iter)
    {
      return status;
    }
    const double factor = this->Active->PredictedBytes();
    this->Heavy->Release();
    this->Light = std::make_unique<EigenSolver>(MatrixKind::Indefinite);
    this->Iter->SetSaddlePointBlocks(this->Primal);
    this->Active = this->Iter.get();
    const LinearStatus iterative = this->Forward(this->Iter->Analyse(a, maxBytes, false));
    this->IterativeChosen = iterative == LinearStatus::Ok;
    if (iterative == LinearStatus::TooLarge)
    {
      this->RefusedBytes = factor; // the factor's, as the refusal says
    }
    return iterative;
  }
  bool Iterative() const override { return this->IterativeChosen; }
  void SetSolveTolerance(double relative) override
  {
    if (this->IterativeChosen)
    {
      this->Iter->SetSolveTolerance(relative);
    }
  }
  long long KrylovIterations() const override
  {
    return this->Iter ? this->Iter->KrylovIterations() : 0;
  }
  double PredictedBytes() const override
  {
    return this->RefusedBytes >= 0.0 ? this->RefusedBytes : this->Active->PredictedBytes();
  }
  double PredictedFlops() const override { return this->Active->PredictedFlops(); }
  LinearStatus Factorize(const SymmetricMatrix& a) override
  {
    if (this->IterativeChosen)
    {
      return this->Forward(this->Iter->Factorize(a));
    }
    return this->FactorizeDirect(a);
  }
  void Release() override
  {
    if (this->Iter)
    {
      this->Iter->Release();
    }
    this->IterativeChosen = false;
    this->ReleaseDirect();
  }
  int NegativeEigenvalues() const override { return this->Active->NegativeEigenvalues(); }
  bool Solve(Eigen::VectorXd& x) override
  {
    if (this->IterativeChosen)
    {
      return this->Forward(this->Iter->Solve(x));
    }
    return this->SolveDirect(x);
  }

private:
  LinearStatus AnalyseDirect(const SymmetricMatrix& a, double maxBytes, bool reuseOrdering)
  {
    const double n = static_cast<double>(a.cols());
    const bool similar = std::abs(n - this->LastUnknowns) <= 0.1 * n;
    this->LastUnknowns = n;
    this->MaxBytes = maxBytes;
    this->HeavyReady = false;
    this->Active = this->Light.get();
    if (n >= this->HeavyUnknownsLimit)
    {
      this->HeavyChosen = true;
      this->Since = 0;
      this->ChooseHeavy(static_cast<bool>(this->MakeMixed));
      this->Light = std::make_unique<EigenSolver>(MatrixKind::Indefinite);
    }
    else if (!(this->HeavyChosen && similar && this->Since < FreshChoices))
    {
      const LinearStatus light = this->Light->Analyse(a, maxBytes, reuseOrdering);
      this->HeavyChosen =
        light != LinearStatus::Ok || this->Light->PredictedFlops() > LightFlopsPerUnknown * n;
      this->Since = 0;
      // Eigen's estimate also when its analysis refused the factor as too large for maxBytes.
      this->ChooseHeavy(this->HeavyChosen && this->MakeMixed &&
        this->Light->PredictedBytes() > this->MixedBytesLimit);
      if (!this->HeavyChosen)
      {
        return LinearStatus::Ok;
      }
      this->Light = std::make_unique<EigenSolver>(MatrixKind::Indefinite);
    }
    ++this->Since;
    this->Active = this->Heavy.get();
    this->HeavyReady = true;
    return this->Forward(this->Heavy->Analyse(a, maxBytes, reuseOrdering));
  }
  LinearStatus FactorizeDirect(const SymmetricMatrix& a)
  {
    if (this->HeavyChosen)
    {
      this->Active = this->Heavy.get();
      return this->Forward(this->Heavy->Factorize(a));
    }
    this->Active = this->Light.get();
    this->Copy = a; // for the solves' check (the caller may change a's values afterwards)
    this->CopyNorm = InfinityNorm(a);
    // A wrong inertia is Eigen's to tell where no pivot is near zero (the shift keeps H's own
    // pivots away from it); with a pivot that small, only a pivoting factorization can.
    if (this->Light->Factorize(a) == LinearStatus::Ok &&
      (this->Stable(*this->Light) || this->Light->SmallestPivotRatio() > TrustedPivotRatio))
    {
      return LinearStatus::Ok;
    }
    return this->FactorizeHeavy(a);
  }
  void ReleaseDirect()
  {
    this->Light = std::make_unique<EigenSolver>(MatrixKind::Indefinite);
    this->Active = this->Light.get();
    this->Heavy->Release();
    this->HeavyReady = false;
    this->Copy = SymmetricMatrix();
  }
  bool SolveDirect(Eigen::VectorXd& x)
  {
    if (this->Active != this->Light.get())
    {
      return this->Forward(this->Heavy->Solve(x));
    }
    const Eigen::VectorXd b = x;
    if (this->Light->Solve(x) && this->Accurate(b, x))
    {
      return true;
    }
    x = b;
    if (this->FactorizeHeavy(this->Copy) != LinearStatus::Ok)
    {
      return false;
    }
    if (!this->Stable(*this->Heavy))
    {
      // The inertia the caller read was Eigen's: with pivoting it is not a stable foam's.
      this->Why = "the pivoting factorization has the inertia of a saddle";
      return false;
    }
    return this->Forward(this->Heavy->Solve(x));
  }
  /** The heavy back-end's (mumps-mixed: its unrefined single solve), else Solve. */
  bool Precondition(Eigen::VectorXd& x) override
  {
    if (this->IterativeChosen)
    {
      return this->Solve(x);
    }
    if (this->Active != this->Light.get())
    {
      return this->Forward(this->Heavy->Precondition(x));
    }
    return this->Solve(x);
  }

  /** Operations per unknown below which Eigen's factor counts as light. */
  static constexpr double LightFlopsPerUnknown = 5000.0;
  static constexpr int FreshChoices = 16;
  /** The largest normwise backward error |b - A x| / (|A| |x| + |b|) (infinity norms) of a
   *  solve without pivoting. Measured on 10,000-cell networks: 3e-17 to 1e-13. */
  static constexpr double BackwardError = 1e-10;
  /** Eigen's count of negative pivots is trusted when it is a saddle's if its smallest pivot is
   *  above this fraction of the largest. Measured: the stable 12-cell flower that Eigen counted
   *  9 too many at the smallest shift had 6e-21; Figure-6 steps 6e-13 to 1e-3, the smallest
   *  at the smallest shift (the rigid motions), 1e-5 and above at shifts of 1e-4 and more. */
  static constexpr double TrustedPivotRatio = 1e-9;

  /** The heavy back-end in single precision (refined in double) or in double; the other one
   *  is dropped. */
  void ChooseHeavy(bool mixed)
  {
    if (mixed == this->HeavyIsMixed)
    {
      return;
    }
    std::unique_ptr<LinearSolver> made = mixed ? this->MakeMixed() : this->MakeDouble();
    if (!made)
    {
      return;
    }
    this->Heavy = std::move(made);
    this->Heavy->SetSaddlePointBlocks(this->Primal);
    this->HeavyIsMixed = mixed;
  }
  /** The same matrix with the pivoting back-end (analysed once per pattern). */
  LinearStatus FactorizeHeavy(const SymmetricMatrix& a)
  {
    this->Active = this->Heavy.get();
    if (!this->HeavyReady)
    {
      const LinearStatus analysed = this->Forward(this->Heavy->Analyse(a, this->MaxBytes, false));
      if (analysed != LinearStatus::Ok)
      {
        return analysed;
      }
      this->HeavyReady = true;
    }
    return this->Forward(this->Heavy->Factorize(a));
  }
  /** The inertia of a stable foam (or no saddle point's blocks were given). */
  bool Stable(const LinearSolver& s) const
  {
    return this->Primal < 0 || s.NegativeEigenvalues() == static_cast<int>(this->Copy.cols()) - this->Primal;
  }
  template <typename T>
  T Forward(T result)
  {
    this->Why = this->Active->Message();
    return result;
  }
  /** |A|_inf: the largest row sum of the symmetric matrix, from its lower triangle. */
  static double InfinityNorm(const SymmetricMatrix& a)
  {
    std::vector<double> rows(a.cols(), 0.0);
    for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    {
      for (SymmetricMatrix::InnerIterator it(a, c); it; ++it)
      {
        rows[it.row()] += std::abs(it.value());
        if (it.row() != c)
        {
          rows[c] += std::abs(it.value());
        }
      }
    }
    return rows.empty() ? 0.0 : *std::max_element(rows.begin(), rows.end());
  }
  bool Accurate(const Eigen::VectorXd& b, const Eigen::VectorXd& x) const
  {
    if (!x.allFinite())
    {
      return false;
    }
    const Eigen::VectorXd r = b - this->Copy.selfadjointView<Eigen::Lower>() * x;
    const double scale = this->CopyNorm * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
    return r.lpNorm<Eigen::Infinity>() <= BackwardError * scale;
  }

  std::unique_ptr<EigenSolver> Light;
  Maker MakeDouble, MakeMixed;
  double MixedBytesLimit;
  double HeavyUnknownsLimit;
  std::unique_ptr<LinearSolver> Heavy;
  bool HeavyIsMixed = false;
  LinearSolver* Active = nullptr;
  SymmetricMatrix Copy; ///< the matrix of Eigen's factorization
  double CopyNorm = 0.0;
  double MaxBytes = 0.0;
  int Primal = -1;
  std::unique_ptr<LinearSolver> Iter; ///< LinearBackend::Iterative, once a factor was too large
  bool IterativeChosen = false; ///< for this analysis: Iter
  double RefusedBytes = -1.0; ///< the factor refused, where Iter did not fit either
  bool HeavyChosen = false; ///< for this analysis: the pivoting back-end alone
  bool HeavyReady = false;  ///< the pivoting back-end has analysed this pattern
  int Since = 0;
  double LastUnknowns = 0.0;
};
} // namespace

KrylovResult PreconditionedGmres(const SymmetricMatrix& a, LinearSolver& preconditioner,
  const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int maxIterations)
{
  return PreconditionedGmres(
    a, [&](Eigen::VectorXd& r) { return preconditioner.Precondition(r); }, b, x, tolerance,
    maxIterations);
}

KrylovResult PreconditionedGmres(const SymmetricMatrix& a,
  const std::function<bool(Eigen::VectorXd&)>& apply, const Eigen::VectorXd& b, Eigen::VectorXd& x,
  double tolerance, int maxIterations, double stopBelowRitz)
{
  KrylovResult out;
  x.setZero(b.size());
  const double beta = b.norm();
  if (!(beta > 0.0) || !std::isfinite(beta) || maxIterations < 1)
  {
    out.solved = beta == 0.0;
    out.residual = 0.0;
    return out;
  }
  // Arnoldi with modified Gram-Schmidt on A M^-1; the least-squares problem by Givens rotations
  // (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., algorithm 9.5).
  const int m = maxIterations;
  std::vector<Eigen::VectorXd> v, z; // the basis, and M^-1 of it (x = Z y: no solve at the end)
  v.reserve(m + 1);
  z.reserve(m);
  v.push_back(b / beta);
  Eigen::MatrixXd hessenberg = Eigen::MatrixXd::Zero(m + 1, m);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m + 1, m); // the rotated Hessenberg matrix
  Eigen::VectorXd cosine(m), sine(m), g = Eigen::VectorXd::Zero(m + 1);
  g[0] = beta;
  int k = 0;
  while (k < m)
  {
    z.push_back(v[k]);
    out.iterations = k + 1;
    if (!apply(z.back()))
    {
      return out;
    }
    Eigen::VectorXd w = a.selfadjointView<Eigen::Lower>() * z.back();
    for (int i = 0; i <= k; ++i)
    {
      hessenberg(i, k) = v[i].dot(w);
      w -= hessenberg(i, k) * v[i];
    }
    hessenberg(k + 1, k) = w.norm();
    r.col(k).head(k + 2) = hessenberg.col(k).head(k + 2);
    for (int i = 0; i < k; ++i)
    {
      const double t = cosine[i] * r(i, k) + sine[i] * r(i + 1, k);
      r(i + 1, k) = -sine[i] * r(i, k) + cosine[i] * r(i + 1, k);
      r(i, k) = t;
    }
    const double h = std::hypot(r(k, k), r(k + 1, k));
    if (!(h > 0.0))
    {
      return out; // A M^-1 maps the space to nothing new: singular
    }
    cosine[k] = r(k, k) / h;
    sine[k] = r(k + 1, k) / h;
    r(k, k) = h;
    r(k + 1, k) = 0.0;
    g[k + 1] = -sine[k] * g[k];
    g[k] = cosine[k] * g[k];
    ++k;
    out.residual = std::abs(g[k]) / beta;
    const double next = hessenberg(k, k - 1);
    if (out.residual <= tolerance || !(next > 0.0) || k == m)
    {
      break;
    }
    if (k >= 3 && stopBelowRitz > -std::numeric_limits<double>::infinity())
    {
      const Eigen::EigenSolver<Eigen::MatrixXd> early(hessenberg.topLeftCorner(k, k), false);
      if (early.info() == Eigen::Success && early.eigenvalues().real().minCoeff() < stopBelowRitz)
      {
        break;
      }
    }
    v.push_back(w / next);
  }
  out.iterations = k;
  const Eigen::VectorXd y = r.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  for (int i = 0; i < k; ++i)
  {
    x += y[i] * z[i];
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> ritz(hessenberg.topLeftCorner(k, k), false);
  out.smallestRitz = ritz.info() == Eigen::Success ? ritz.eigenvalues().real().minCoeff()
                                                    : -std::numeric_limits<double>::infinity();
  out.solved = x.allFinite();
  return out;
}

std::unique_ptr<LinearSolver> MakeEigenSolver(MatrixKind kind)
{
  return std::make_unique<EigenSolver>(kind);
}

std::unique_ptr<LinearSolver> MakeAutoIndefiniteSolver(double mixedBytes, double heavyUnknowns)
{
  std::unique_ptr<LinearSolver> heavy = MakeMumpsSolver(MatrixKind::Indefinite);
  if (!heavy)
  {
    return nullptr;
  }
  // Eigen where light, else MUMPS: in double, or in single precision above mixedBytes.
  return std::make_unique<SizedSolver>(std::move(heavy),
    []() { return MakeMumpsSolver(MatrixKind::Indefinite); },
    []() { return MakeMixedMumpsSolver(MatrixKind::Indefinite); }, mixedBytes, heavyUnknowns);
}

std::unique_ptr<LinearSolver> MakeLinearSolver(
  MatrixKind kind, LinearBackend backend, std::string* why)
{
  std::unique_ptr<LinearSolver> s;
  switch (backend)
  {
    case LinearBackend::Auto:
      s = kind == MatrixKind::Indefinite ? MakeAutoIndefiniteSolver(MixedBytes, HeavyUnknowns)
                                         : MakeCholmodSolver(kind);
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
    case LinearBackend::MumpsMixed:
      s = MakeMixedMumpsSolver(kind);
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
    case LinearBackend::Iterative:
      s = MakePetscSolver(kind, true);
      break;
  }
  if (!s && why)
  {
    *why = std::string("the linear solver '") + LinearBackendName(backend) +
      "' is not built into this FoamVTK";
  }
  return s;
}

} // namespace foam
