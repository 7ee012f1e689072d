// The Levenberg-Marquardt Newton system of FoamNewton.h (the reference): the residual rows of
// FoamEquations.h and the damped normal equations (J^T J + lambda D) dz = -J^T r.
#include "FoamNewtonSystem.h"

#include "FoamEquations.h"
#include "FoamGeometry.h"
#include "FoamText.h"

#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <vector>

namespace foam
{

namespace
{
/**
 * The residual-row system: unknowns (junction positions, real-cell pressures / gamma, film
 * bulges) and equations in ResidualLayout's order, with the local dependencies needed to
 * difference each unknown cheaply.
 */
class ResidualSystem
{
public:
  ResidualSystem(Mesh& m, double gamma)
    : M(m)
    , Gamma(gamma)
    , Layout(m)
  {
  }

  int Unknowns() const { return this->Layout.Size; }

  double Get(int i) const
  {
    const Index nv = this->M.NumberOfJunctions();
    if (i < 2 * nv)
    {
      return (i & 1) ? this->M.junctions[i / 2].pos.y : this->M.junctions[i / 2].pos.x;
    }
    if (i < this->Layout.FirstBulge)
    {
      return this->M.cells[this->CellOf(i)].pressure / this->Gamma;
    }
    return this->M.bulges[i - this->Layout.FirstBulge];
  }

  void Set(int i, double value)
  {
    const Index nv = this->M.NumberOfJunctions();
    if (i < 2 * nv)
    {
      ((i & 1) ? this->M.junctions[i / 2].pos.y : this->M.junctions[i / 2].pos.x) = value;
    }
    else if (i < this->Layout.FirstBulge)
    {
      this->M.cells[this->CellOf(i)].pressure = value * this->Gamma;
    }
    else
    {
      this->M.bulges[i - this->Layout.FirstBulge] = value;
    }
  }

  /** Equation rows that depend on unknown i. */
  void Rows(int i, std::vector<int>& rows) const
  {
    rows.clear();
    const Mesh& m = this->M;
    const Index nv = m.NumberOfJunctions();
    auto areaRow = [&](Index f) {
      if (!m.IsGhost(f))
      {
        rows.push_back(this->Layout.AreaRow(f));
      }
    };
    auto angleRows = [&](Index v) {
      rows.push_back(this->Layout.FirstAngle + 2 * v);
      rows.push_back(this->Layout.FirstAngle + 2 * v + 1);
    };
    if (i < 2 * nv)
    {
      const Index v = i / 2;
      Index h = m.junctions[v].halfEdge;
      angleRows(v);
      for (int k = 0; k < 3; ++k)
      {
        areaRow(m.Face(h));
        angleRows(m.Dest(h));
        rows.push_back(this->Layout.FirstLaplace + Mesh::FilmOf(h));
        h = m.NextAround(h);
      }
    }
    else if (i < this->Layout.FirstBulge)
    {
      for (Index h : m.FaceHalfEdges(this->CellOf(i)))
      {
        rows.push_back(this->Layout.FirstLaplace + Mesh::FilmOf(h));
      }
    }
    else
    {
      const Index e = i - this->Layout.FirstBulge;
      areaRow(m.Face(2 * e));
      areaRow(m.Face(2 * e + 1));
      angleRows(m.Origin(2 * e));
      angleRows(m.Origin(2 * e + 1));
      rows.push_back(this->Layout.FirstLaplace + e);
    }
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  }

  double Row(int r) const { return ResidualRow(this->M, this->Layout, this->Gamma, r); }

  Eigen::VectorXd Residual() const
  {
    Eigen::VectorXd r(this->Unknowns());
#pragma omp parallel for schedule(static)
    for (int i = 0; i < this->Unknowns(); ++i)
    {
      r[i] = this->Row(i);
    }
    return r;
  }

  double Step(int i) const
  {
    const Index nv = this->M.NumberOfJunctions();
    return i < 2 * nv ? 1e-7 : (i < this->Layout.FirstBulge ? 1e-6 : 1e-7);
  }

  Index CellOf(int unknown) const { return this->Layout.AreaCell[unknown - this->Layout.FirstPressure]; }

  /**
   * Every closed-form entry (FoamEquations.h), rows of cells, then of junctions, then of films;
   * with `starts`, the index of each cell's, junction's and film's first entry too.
   */
  void AnalyticJacobian(std::vector<Eigen::Triplet<double>>& t,
    std::vector<int> (*starts)[3] = nullptr) const
  {
    t.clear();
    auto emit = [&t](int row, int col, double value) { t.emplace_back(row, col, value); };
    auto start = [&](int kind) {
      if (starts)
      {
        (*starts)[kind].push_back(static_cast<int>(t.size()));
      }
    };
    if (starts)
    {
      for (std::vector<int>& s : *starts)
      {
        s.clear();
      }
    }
    for (Index f : this->Layout.AreaCell)
    {
      start(0);
      AreaRowEntries(this->M, this->Layout, f, emit);
    }
    for (Index v = 0; v < this->M.NumberOfJunctions(); ++v)
    {
      start(1);
      AngleRowEntries(this->M, this->Layout, v, emit);
    }
    for (Index e = 0; e < this->M.NumberOfFilms(); ++e)
    {
      start(2);
      LaplaceRowEntries(this->M, this->Layout, this->Gamma, e, emit);
    }
  }

  /** The Jacobian by central differences, each unknown touching only its own rows. */
  void DifferenceJacobian(std::vector<Eigen::Triplet<double>>& triplets)
  {
    triplets.clear();
    std::vector<int> rows;
    for (int i = 0; i < this->Unknowns(); ++i)
    {
      this->Rows(i, rows);
      const double x = this->Get(i);
      const double s = this->Step(i);
      std::vector<double> plus(rows.size());
      this->Set(i, x + s);
      for (std::size_t k = 0; k < rows.size(); ++k)
      {
        plus[k] = this->Row(rows[k]);
      }
      this->Set(i, x - s);
      for (std::size_t k = 0; k < rows.size(); ++k)
      {
        const double d = (plus[k] - this->Row(rows[k])) / (2.0 * s);
        if (d != 0.0)
        {
          triplets.emplace_back(rows[k], i, d);
        }
      }
      this->Set(i, x);
    }
  }

  /** Where equation r lives, for failure reports. */
  std::string Place(int r) const
  {
    const Mesh& m = this->M;
    if (r < this->Layout.FirstAngle)
    {
      const Index f = this->Layout.AreaCell[r];
      return Cat("the area of cell ", f, " (BubbleId ", m.cells[f].id, ")");
    }
    if (r < this->Layout.FirstLaplace)
    {
      const Index v = (r - this->Layout.FirstAngle) / 2;
      return Cat("the angles at junction ", v, " (", m.junctions[v].pos.x, ", ",
        m.junctions[v].pos.y, ")");
    }
    const Index e = r - this->Layout.FirstLaplace;
    return Cat("the curvature of film ", e, " between junctions ", m.Origin(2 * e), " and ",
      m.Dest(2 * e));
  }

  Mesh& M;
  double Gamma;
  ResidualLayout Layout;
};

/**
 * The closed-form Jacobian J in a pattern fixed for the topology, and the lower triangle of
 * J^T J (with its whole diagonal) in a pattern fixed with it: after Analyse, each iteration only
 * fills values, in parallel (rows of different cells, junctions and films are disjoint; columns of
 * J^T J are independent), with no allocation of matrices.
 */
class NormalEquations
{
public:
  /**
   * The pattern of J and of the lower triangle of J^T J. Refuses (returns why) before forming
   * J^T J when it is too large for the limits of o: it has at most sum r (r + 1) / 2 entries
   * over the rows of J with r entries each, and a row of r entries makes a dense block whose
   * factorization alone takes r^3 / 3 operations (a cell's area row couples all its sides).
   */
  std::string Analyse(const ResidualSystem& sys, const NewtonOptions& o)
  {
    const int n = sys.Unknowns();
    std::vector<Eigen::Triplet<double>> t;
    sys.AnalyticJacobian(t, &this->Start);
    this->J.resize(n, n);
    this->J.setFromTriplets(t.begin(), t.end());
    this->J.makeCompressed();
    this->Slot.resize(t.size());
    for (std::size_t k = 0; k < t.size(); ++k)
    {
      this->Slot[k] = this->Find(this->J, t[k].row(), t[k].col());
    }
    // J by rows: the columns of each row ascending, with the index of each value in J.
    const int* outer = this->J.outerIndexPtr();
    const int* inner = this->J.innerIndexPtr();
    this->RowStart.assign(n + 1, 0);
    for (int p = 0; p < outer[n]; ++p)
    {
      ++this->RowStart[inner[p] + 1];
    }
    for (int i = 0; i < n; ++i)
    {
      this->RowStart[i + 1] += this->RowStart[i];
    }
    {
      double entries = 0.0, widest = 0.0;
      for (int i = 0; i < n; ++i)
      {
        const double r = this->RowStart[i + 1] - this->RowStart[i];
        entries += 0.5 * r * (r + 1.0);
        widest = std::max(widest, r);
      }
      if (o.maxFactorBytes > 0.0 && 12.0 * entries > o.maxFactorBytes)
      {
        return Cat("the normal equations of ", n, " unknowns would need up to ",
          std::round(12.0 * entries / 1048576.0), " MiB, more than the limit of ",
          std::round(o.maxFactorBytes / 1048576.0), " MiB (a row of J couples ", widest,
          " unknowns)");
      }
      if (o.maxFactorFlops > 0.0 && widest * widest * widest / 3.0 > o.maxFactorFlops)
      {
        return Cat("the factorization of ", n, " unknowns would take at least ",
          std::round(widest * widest * widest / 3e9), " GFlop, more than the limit of ",
          std::round(o.maxFactorFlops / 1e9), " GFlop (a row of J couples ", widest,
          " unknowns: a cell of very many sides)");
      }
    }
    this->RowColumn.resize(outer[n]);
    this->RowValue.resize(outer[n]);
    std::vector<int> fill(this->RowStart.begin(), this->RowStart.end() - 1);
    for (int c = 0; c < n; ++c)
    {
      for (int p = outer[c]; p < outer[c + 1]; ++p)
      {
        const int q = fill[inner[p]]++;
        this->RowColumn[q] = c;
        this->RowValue[q] = p;
      }
    }
    // The lower triangle of J^T J: column j holds every c >= j that shares a row of J with j.
    std::vector<int> mark(n, -1), rows;
    std::vector<int> aOuter(n + 1, 0), aInner;
    for (int j = 0; j < n; ++j)
    {
      rows.clear();
      rows.push_back(j);
      mark[j] = j;
      for (int p = outer[j]; p < outer[j + 1]; ++p)
      {
        const int k = inner[p];
        for (int q = this->RowStart[k]; q < this->RowStart[k + 1]; ++q)
        {
          const int c = this->RowColumn[q];
          if (c > j && mark[c] != j)
          {
            mark[c] = j;
            rows.push_back(c);
          }
        }
      }
      std::sort(rows.begin(), rows.end());
      aInner.insert(aInner.end(), rows.begin(), rows.end());
      aOuter[j + 1] = static_cast<int>(aInner.size());
    }
    this->A.resize(n, n);
    this->A.resizeNonZeros(static_cast<Eigen::Index>(aInner.size()));
    std::copy(aOuter.begin(), aOuter.end(), this->A.outerIndexPtr());
    std::copy(aInner.begin(), aInner.end(), this->A.innerIndexPtr());
    std::fill(this->A.valuePtr(), this->A.valuePtr() + aInner.size(), 0.0);
    return std::string();
  }

  /** The closed-form values of J, in parallel. */
  void FillJacobian(const ResidualSystem& sys)
  {
    double* value = this->J.valuePtr();
    const int nnz = static_cast<int>(this->J.nonZeros());
    const int cells = static_cast<int>(sys.Layout.AreaCell.size());
    const int nv = static_cast<int>(sys.M.NumberOfJunctions());
    const int ne = static_cast<int>(sys.M.NumberOfFilms());
    const int* slot = this->Slot.data();
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (int p = 0; p < nnz; ++p)
      {
        value[p] = 0.0;
      }
#pragma omp for schedule(static) nowait
      for (int i = 0; i < cells; ++i)
      {
        int k = this->Start[0][i];
        AreaRowEntries(sys.M, sys.Layout, sys.Layout.AreaCell[i], [&](int, int, double x) { value[slot[k++]] += x; });
      }
#pragma omp for schedule(static) nowait
      for (int v = 0; v < nv; ++v)
      {
        int k = this->Start[1][v];
        AngleRowEntries(sys.M, sys.Layout, v, [&](int, int, double x) { value[slot[k++]] += x; });
      }
#pragma omp for schedule(static)
      for (int e = 0; e < ne; ++e)
      {
        int k = this->Start[2][e];
        LaplaceRowEntries(sys.M, sys.Layout, sys.Gamma, e, [&](int, int, double x) { value[slot[k++]] += x; });
      }
    }
  }

  /** Values of J from triplets (the differences); false if one lies outside the pattern. */
  bool SetJacobian(const std::vector<Eigen::Triplet<double>>& t)
  {
    std::fill(this->J.valuePtr(), this->J.valuePtr() + this->J.nonZeros(), 0.0);
    for (const Eigen::Triplet<double>& x : t)
    {
      const int p = this->Find(this->J, x.row(), x.col());
      if (p < 0)
      {
        return false;
      }
      this->J.valuePtr()[p] += x.value();
    }
    return true;
  }

  /** A = lower(J^T J), column by column in parallel. */
  void Product()
  {
    const int n = static_cast<int>(this->A.cols());
    const int* jOuter = this->J.outerIndexPtr();
    const int* jInner = this->J.innerIndexPtr();
    const double* jValue = this->J.valuePtr();
    const int* aOuter = this->A.outerIndexPtr();
    const int* aInner = this->A.innerIndexPtr();
    double* aValue = this->A.valuePtr();
#pragma omp parallel
    {
      std::vector<int> where(n);
#pragma omp for schedule(dynamic, 512)
      for (int j = 0; j < n; ++j)
      {
        for (int p = aOuter[j]; p < aOuter[j + 1]; ++p)
        {
          where[aInner[p]] = p;
          aValue[p] = 0.0;
        }
        for (int p = jOuter[j]; p < jOuter[j + 1]; ++p)
        {
          const int k = jInner[p];
          const double x = jValue[p];
          for (int q = this->RowStart[k]; q < this->RowStart[k + 1]; ++q)
          {
            const int c = this->RowColumn[q];
            if (c >= j)
            {
              aValue[where[c]] += x * jValue[this->RowValue[q]];
            }
          }
        }
      }
    }
  }

  /** Index of the diagonal entry of column j of A (the first: rows ascend from j). */
  int Diagonal(int j) const { return this->A.outerIndexPtr()[j]; }

  Eigen::SparseMatrix<double> J;
  Eigen::SparseMatrix<double> A;

private:
  static int Find(const Eigen::SparseMatrix<double>& m, int row, int col)
  {
    const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
    const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return it != end && *it == row ? static_cast<int>(it - m.innerIndexPtr()) : -1;
  }

  std::vector<int> Slot;
  std::vector<int> Start[3]; ///< first entry of each cell, junction and film (AnalyticJacobian)
  std::vector<int> RowStart, RowColumn, RowValue;
};

/** Levenberg-Marquardt on the residual rows. */
class LevenbergMarquardtSystem final : public NewtonSystem
{
public:
  LevenbergMarquardtSystem(Mesh& m, const NewtonOptions& o, LinearSolver& s)
    : M(m)
    , O(o)
    , Solver(s)
  {
  }

  bool Rebuild(IterationResult& out) override
  {
    this->System = std::make_unique<ResidualSystem>(this->M, this->O.gamma);
    this->Res = this->System->Residual();
    const std::string dense = this->Normal.Analyse(*this->System, this->O);
    if (!dense.empty())
    {
      out.failure = dense;
      out.limit = true;
      return false;
    }
    const int n = this->System->Unknowns();
    this->DiagonalValues.resize(n);
    this->Saved.resize(n);
    this->Lambda = std::max(this->Lambda, 1e-6);
    this->Fresh = true;
    return this->Check(out);
  }

  IterationResult Iterate() override
  {
    IterationResult out;
    ResidualSystem& sys = *this->System;
    Mesh& m = this->M;
    const int n = sys.Unknowns();
    if (this->O.closedFormJacobian)
    {
      this->Normal.FillJacobian(sys);
    }
    else
    {
      sys.DifferenceJacobian(this->Triplets);
      if (!this->Normal.SetJacobian(this->Triplets))
      {
        out.failure = "internal error: a difference quotient outside the closed-form pattern";
        return out;
      }
    }
    const Eigen::VectorXd g = this->Normal.J.transpose() * this->Res;
    const double n0 = this->Res.norm();
    SimpleCells(m, this->Simple);
    // Takes the step dz if it keeps the films and cells valid and lowers the residual norm;
    // otherwise restores the state.
    auto attempt = [&](const Eigen::VectorXd& dz) {
      for (int i = 0; i < n; ++i)
      {
        this->Saved[i] = sys.Get(i);
        sys.Set(i, this->Saved[i] + dz[i]);
      }
      if (!StepBreaksCells(m, this->Simple))
      {
        Eigen::VectorXd res1 = sys.Residual();
        const double n1 = res1.norm();
        if (std::isfinite(n1) && n1 < n0)
        {
          this->Res.swap(res1);
          this->LastRatio = n1 / n0;
          return true;
        }
      }
      for (int i = 0; i < n; ++i)
      {
        sys.Set(i, this->Saved[i]);
      }
      return false;
    };
    // The damped matrix keeps one pattern for every lambda: factorize it with the analysis of
    // its topology.
    this->Normal.Product();
    SymmetricMatrix& A = this->Normal.A;
    double* value = A.valuePtr();
    for (int i = 0; i < n; ++i)
    {
      this->DiagonalValues[i] = value[this->Normal.Diagonal(i)];
    }
    if (this->Fresh)
    {
      this->Fresh = false;
      ++this->Analyses;
      const LinearStatus status = this->Solver.Analyse(A, this->O.maxFactorBytes);
      if (status != LinearStatus::Ok)
      {
        out.failure = status == LinearStatus::TooLarge
          ? Cat("the factorization of ", n, " unknowns would need ",
              std::round(this->Solver.PredictedBytes() / 1048576.0), " MiB, more than the limit of ",
              std::round(this->O.maxFactorBytes / 1048576.0), " MiB")
          : this->Solver.Message();
        out.limit = status == LinearStatus::TooLarge;
        return out;
      }
      const double flops = this->Solver.PredictedFlops();
      if (this->O.maxFactorFlops > 0.0 && flops > this->O.maxFactorFlops)
      {
        out.failure = Cat("the factorization of ", n, " unknowns would take ",
          std::round(flops / 1e9), " GFlop, more than the limit of ",
          std::round(this->O.maxFactorFlops / 1e9), " GFlop");
        out.limit = true;
        return out;
      }
    }
    for (int tries = 0; tries < 12 && !out.accepted; ++tries)
    {
      for (int i = 0; i < n; ++i)
      {
        value[this->Normal.Diagonal(i)] = this->DiagonalValues[i] + this->Lambda * (1.0 + this->DiagonalValues[i]);
      }
      ++this->Factorizations;
      if (this->Solver.Factorize(A) != LinearStatus::Ok)
      {
        this->Lambda *= 10.0;
        continue;
      }
      Eigen::VectorXd dz = -g;
      out.accepted = this->Solver.Solve(dz) && attempt(dz);
      // A step that cut the residual well says the linear model is good: much less damping
      // (Marquardt's scaling damps the soft modes around short films strongly, and a slow
      // decrease of lambda turned quadratic convergence into a linear one with ratio 0.1-0.2).
      const double cut = this->LastRatio < 0.1 ? 1e-3 : (this->LastRatio < 0.5 ? 0.1 : 0.5);
      this->Lambda = out.accepted ? std::max(this->Lambda * cut, 1e-12) : 10.0 * this->Lambda;
    }
    out.step = out.accepted ? 1.0 : 0.0;
    out.stalled = !out.accepted;
    return out;
  }

  std::string Worst() const override
  {
    const Eigen::VectorXd& res = this->Res;
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < res.size(); ++i)
    {
      if (!std::isfinite(res[i]))
      {
        return Cat("not finite: ", this->System->Place(static_cast<int>(i)));
      }
      if (std::abs(res[i]) > std::abs(res[k]))
      {
        k = i;
      }
    }
    return Cat("largest residual ", res.size() ? res[k] : 0.0, " in ",
      res.size() ? this->System->Place(static_cast<int>(k)) : std::string("nothing"));
  }

private:
  bool Check(IterationResult& out)
  {
    if (!std::isfinite(this->Res.norm()))
    {
      out.failure = Cat("the state is not a foam: ", this->Worst());
      return false;
    }
    return true;
  }

  Mesh& M;
  const NewtonOptions& O;
  LinearSolver& Solver;
  std::unique_ptr<ResidualSystem> System;
  NormalEquations Normal;
  Eigen::VectorXd Res;
  std::vector<double> DiagonalValues, Saved;
  std::vector<Eigen::Triplet<double>> Triplets;
  std::vector<char> Simple;
  double Lambda = 1e-6;
  double LastRatio = 1.0; ///< residual norm after / before the last accepted step
  bool Fresh = true;
};
} // namespace

std::unique_ptr<NewtonSystem> MakeLevenbergMarquardtSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver)
{
  return std::make_unique<LevenbergMarquardtSystem>(mesh, options, solver);
}

void NewtonJacobians(Mesh& m, double gamma, Eigen::SparseMatrix<double>& analytic,
  Eigen::SparseMatrix<double>& differences)
{
  ResidualSystem sys(m, gamma);
  std::vector<Eigen::Triplet<double>> t;
  sys.AnalyticJacobian(t);
  analytic.resize(sys.Unknowns(), sys.Unknowns());
  analytic.setFromTriplets(t.begin(), t.end());
  sys.DifferenceJacobian(t);
  differences.resize(sys.Unknowns(), sys.Unknowns());
  differences.setFromTriplets(t.begin(), t.end());
}

} // namespace foam
