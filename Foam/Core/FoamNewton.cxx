#include "FoamNewton.h"

#include "FoamGeometry.h"
#include "FoamText.h"
#include "FoamTopology.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef FOAMVTK_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>
#ifndef FOAM_SHRINKS
#define FOAM_SHRINKS 3
#endif

namespace foam
{

namespace
{
constexpr double TwoPiOverThree = 2.0 * Pi / 3.0;
/** Systems smaller than this (about 2,000 cells) are assembled on one thread: below it, waking
 *  threads costs more than they gain. (CHOLMOD's supernodal factorization is not affected: it
 *  asks for CHOLMOD_OMP_NUM_THREADS threads explicitly; small systems avoid it instead.) */
constexpr int ParallelUnknowns = 20000;

/** Below this (about 600 cells) the simplicial Cholesky factorization beats the supernodal one. */
constexpr int SupernodalUnknowns = 5000;

/** While alive, parallel regions started by this thread use one thread (if asked to). */
class SerialScope
{
public:
  explicit SerialScope(bool serial)
    : Saved(omp_get_max_threads())
  {
    if (serial)
    {
      omp_set_num_threads(1);
    }
  }
  ~SerialScope() { omp_set_num_threads(this->Saved); }
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

private:
  int Saved;
};

/**
 * The global system: unknowns (junction positions, real-cell pressures / gamma, film bulges) and
 * equations (relative area errors, two angle errors per junction, Laplace residuals), with the
 * local dependencies needed to difference each unknown cheaply.
 */
class GlobalSystem
{
public:
  GlobalSystem(Mesh& m, double gamma)
    : M(m)
    , Gamma(gamma)
  {
    this->CellUnknown.assign(m.NumberOfFaces(), -1);
    int k = 2 * m.NumberOfJunctions();
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        this->CellUnknown[f] = k++;
      }
    }
    this->FirstBulge = k;
    this->Size = k + m.NumberOfFilms();
    // Equations: areas of real cells (same order as their pressures), then angles, then Laplace.
    this->FirstAngle = m.NumberOfCells();
    this->FirstLaplace = this->FirstAngle + 2 * m.NumberOfJunctions();
    this->BuildAreaRows();
  }

  int Unknowns() const { return this->Size; }

  double Get(int i) const
  {
    const Index nv = this->M.NumberOfJunctions();
    if (i < 2 * nv)
    {
      return (i & 1) ? this->M.junctions[i / 2].pos.y : this->M.junctions[i / 2].pos.x;
    }
    if (i < this->FirstBulge)
    {
      return this->M.cells[this->CellOf(i)].pressure / this->Gamma;
    }
    return this->M.bulges[i - this->FirstBulge];
  }

  void Set(int i, double value)
  {
    const Index nv = this->M.NumberOfJunctions();
    if (i < 2 * nv)
    {
      ((i & 1) ? this->M.junctions[i / 2].pos.y : this->M.junctions[i / 2].pos.x) = value;
    }
    else if (i < this->FirstBulge)
    {
      this->M.cells[this->CellOf(i)].pressure = value * this->Gamma;
    }
    else
    {
      this->M.bulges[i - this->FirstBulge] = value;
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
        rows.push_back(this->AreaRow(f));
      }
    };
    auto angleRows = [&](Index v) {
      rows.push_back(this->FirstAngle + 2 * v);
      rows.push_back(this->FirstAngle + 2 * v + 1);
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
        rows.push_back(this->FirstLaplace + Mesh::FilmOf(h));
        h = m.NextAround(h);
      }
    }
    else if (i < this->FirstBulge)
    {
      const Index f = this->CellOf(i);
      for (Index h : m.FaceHalfEdges(f))
      {
        rows.push_back(this->FirstLaplace + Mesh::FilmOf(h));
      }
    }
    else
    {
      const Index e = i - this->FirstBulge;
      areaRow(m.Face(2 * e));
      areaRow(m.Face(2 * e + 1));
      angleRows(m.Origin(2 * e));
      angleRows(m.Origin(2 * e + 1));
      rows.push_back(this->FirstLaplace + e);
    }
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  }

  double Row(int r) const
  {
    const Mesh& m = this->M;
    if (r < this->FirstAngle)
    {
      const Index f = this->AreaCell[r];
      const double t = m.cells[f].targetArea;
      return (CellArea(m, f) - t) / t;
    }
    if (r < this->FirstLaplace)
    {
      const Index v = (r - this->FirstAngle) / 2;
      Index h = m.junctions[v].halfEdge;
      Vec2 t[3];
      for (int k = 0; k < 3; ++k)
      {
        t[k] = StartTangent(m, h);
        h = m.NextAround(h);
      }
      const int k = (r - this->FirstAngle) % 2;
      double a = std::atan2(Cross(t[k + 1], t[k]), Dot(t[k], t[k + 1]));
      if (a < 0.0)
      {
        a += 2.0 * Pi;
      }
      return a - TwoPiOverThree;
    }
    const Index e = r - this->FirstLaplace;
    const Vec2 c = m.Chord(2 * e);
    const double L = std::hypot(c.x, c.y);
    const double dp = m.cells[m.Face(2 * e)].pressure - m.cells[m.Face(2 * e + 1)].pressure;
    return std::sin(m.bulges[e]) - L * dp / (4.0 * this->Gamma);
  }

  Eigen::VectorXd Residual() const
  {
    Eigen::VectorXd r(this->Size);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < this->Size; ++i)
    {
      r[i] = this->Row(i);
    }
    return r;
  }

  double Step(int i) const
  {
    const Index nv = this->M.NumberOfJunctions();
    return i < 2 * nv ? 1e-7 : (i < this->FirstBulge ? 1e-6 : 1e-7);
  }

  void BuildAreaRows()
  {
    this->AreaCell.clear();
    for (Index f = 0; f < this->M.NumberOfFaces(); ++f)
    {
      if (!this->M.IsGhost(f))
      {
        this->AreaCell.push_back(f);
      }
    }
  }

  int AreaRow(Index f) const { return this->CellUnknown[f] - 2 * this->M.NumberOfJunctions(); }
  Index CellOf(int unknown) const { return this->AreaCell[unknown - 2 * this->M.NumberOfJunctions()]; }

  /**
   * The Jacobian in closed form (same rows and columns as the differences): areas by the
   * shoelace and the segment areas, angles by the directions of the unit tangents (each the
   * chord's direction turned by minus the bulge), Laplace residuals directly. Each row belongs to
   * one cell, junction or film, whose entries come from one of the three functions below, always
   * the same number of them in the same order for a given topology (zero-length films included),
   * so that the pattern depends on the topology alone and rows can be filled in parallel.
   */
  template <class Emit>
  void AreaEntries(Index f, Emit&& emit) const
  {
    const Mesh& m = this->M;
    const int row = this->AreaRow(f);
    const double scale = 1.0 / m.cells[f].targetArea;
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    do
    {
      const Index before = m.Prev(h);
      const Index v = m.Origin(h);
      // Shoelace: dA/dx_k = (y_{k+1} - y_{k-1}) / 2, dA/dy_k = (x_{k-1} - x_{k+1}) / 2.
      const Vec2 c = m.Chord(h), cb = m.Chord(before);
      emit(row, 2 * v, scale * 0.5 * (c.y + cb.y));
      emit(row, 2 * v + 1, -scale * 0.5 * (c.x + cb.x));
      // The segment of film h: S(beta, L), beta = Bulge(h).
      const double beta = m.Bulge(h);
      const double L = std::hypot(c.x, c.y);
      const double dSdL = L > 0.0 && beta != 0.0 ? 2.0 * SegmentArea(beta, L) / L : 0.0;
      const Vec2 u = L > 0.0 ? (1.0 / L) * c : Vec2{ 0.0, 0.0 };
      const Index w = m.Dest(h);
      emit(row, 2 * w, scale * dSdL * u.x);
      emit(row, 2 * w + 1, scale * dSdL * u.y);
      emit(row, 2 * v, -scale * dSdL * u.x);
      emit(row, 2 * v + 1, -scale * dSdL * u.y);
      const double sign = (h & 1) ? -1.0 : 1.0;
      emit(row, this->FirstBulge + Mesh::FilmOf(h),
        L > 0.0 ? scale * sign * SegmentAreaDerivative(beta, L) : 0.0);
      h = m.Next(h);
    } while (h != start);
  }

  /** Angles: a_k = phi_k - phi_{k+1} (+ const), phi = direction of the chord - Bulge(h). */
  template <class Emit>
  void AngleEntries(Index v, Emit&& emit) const
  {
    const Mesh& m = this->M;
    Index hk[3];
    Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k)
    {
      hk[k] = h;
      h = m.NextAround(h);
    }
    for (int k = 0; k < 2; ++k)
    {
      const int row = this->FirstAngle + 2 * v + k;
      for (int j = 0; j < 2; ++j)
      {
        const Index he = hk[k + j];
        const double sign = j == 0 ? 1.0 : -1.0; // + d phi_k - d phi_{k+1}
        const Vec2 c = m.Chord(he);
        const double L2 = c.x * c.x + c.y * c.y;
        const Vec2 g{ -c.y / L2, c.x / L2 }; // d(direction)/d(chord)
        const Index w = m.Dest(he);
        emit(row, 2 * w, sign * g.x);
        emit(row, 2 * w + 1, sign * g.y);
        emit(row, 2 * v, -sign * g.x);
        emit(row, 2 * v + 1, -sign * g.y);
        const double bulgeSign = (he & 1) ? -1.0 : 1.0;
        emit(row, this->FirstBulge + Mesh::FilmOf(he), -sign * bulgeSign);
      }
    }
  }

  /** Laplace: sin(theta_e) - L (P_left - P_right) / 4, P = p / gamma. */
  template <class Emit>
  void LaplaceEntries(Index e, Emit&& emit) const
  {
    const Mesh& m = this->M;
    const int row = this->FirstLaplace + e;
    const Index h = 2 * e;
    const Vec2 c = m.Chord(h);
    const double L = std::hypot(c.x, c.y);
    const Index left = m.Face(h), right = m.Face(h + 1);
    const double dP = (m.cells[left].pressure - m.cells[right].pressure) / this->Gamma;
    emit(row, this->FirstBulge + e, std::cos(m.bulges[e]));
    if (!m.IsGhost(left))
    {
      emit(row, this->CellUnknown[left], -L / 4.0);
    }
    if (!m.IsGhost(right))
    {
      emit(row, this->CellUnknown[right], L / 4.0);
    }
    const Vec2 u = L > 0.0 ? (1.0 / L) * c : Vec2{ 0.0, 0.0 };
    const Index a = m.Origin(h), b = m.Dest(h);
    emit(row, 2 * b, -dP / 4.0 * u.x);
    emit(row, 2 * b + 1, -dP / 4.0 * u.y);
    emit(row, 2 * a, dP / 4.0 * u.x);
    emit(row, 2 * a + 1, dP / 4.0 * u.y);
  }

  /**
   * Every closed-form entry, rows of cells, then of junctions, then of films; with `starts`, the
   * index of each cell's, junction's and film's first entry too (the same three orders).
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
    for (Index f : this->AreaCell)
    {
      start(0);
      this->AreaEntries(f, emit);
    }
    for (Index v = 0; v < this->M.NumberOfJunctions(); ++v)
    {
      start(1);
      this->AngleEntries(v, emit);
    }
    for (Index e = 0; e < this->M.NumberOfFilms(); ++e)
    {
      start(2);
      this->LaplaceEntries(e, emit);
    }
  }

  /** The Jacobian by central differences, each unknown touching only its own rows. */
  void DifferenceJacobian(std::vector<Eigen::Triplet<double>>& triplets)
  {
    triplets.clear();
    std::vector<int> rows;
    for (int i = 0; i < this->Size; ++i)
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
    if (r < this->FirstAngle)
    {
      const Index f = this->AreaCell[r];
      return Cat("the area of cell ", f, " (BubbleId ", m.cells[f].id, ")");
    }
    if (r < this->FirstLaplace)
    {
      const Index v = (r - this->FirstAngle) / 2;
      return Cat("the angles at junction ", v, " (", m.junctions[v].pos.x, ", ",
        m.junctions[v].pos.y, ")");
    }
    const Index e = r - this->FirstLaplace;
    return Cat("the curvature of film ", e, " between junctions ", m.Origin(2 * e), " and ",
      m.Dest(2 * e));
  }

  Mesh& M;
  double Gamma;
  std::vector<int> CellUnknown;
  std::vector<Index> AreaCell;
  int FirstBulge = 0;
  int FirstAngle = 0;
  int FirstLaplace = 0;
  int Size = 0;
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
  void Analyse(const GlobalSystem& sys)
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
  }

  /** The closed-form values of J, in parallel. */
  void FillJacobian(const GlobalSystem& sys)
  {
    double* value = this->J.valuePtr();
    const int nnz = static_cast<int>(this->J.nonZeros());
    const int cells = static_cast<int>(sys.AreaCell.size());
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
        sys.AreaEntries(sys.AreaCell[i], [&](int, int, double x) { value[slot[k++]] += x; });
      }
#pragma omp for schedule(static) nowait
      for (int v = 0; v < nv; ++v)
      {
        int k = this->Start[1][v];
        sys.AngleEntries(v, [&](int, int, double x) { value[slot[k++]] += x; });
      }
#pragma omp for schedule(static)
      for (int e = 0; e < ne; ++e)
      {
        int k = this->Start[2][e];
        sys.LaplaceEntries(e, [&](int, int, double x) { value[slot[k++]] += x; });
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
} // namespace

void NewtonJacobians(Mesh& m, double gamma, Eigen::SparseMatrix<double>& analytic,
  Eigen::SparseMatrix<double>& differences)
{
  GlobalSystem sys(m, gamma);
  std::vector<Eigen::Triplet<double>> t;
  sys.AnalyticJacobian(t);
  analytic.resize(sys.Unknowns(), sys.Unknowns());
  analytic.setFromTriplets(t.begin(), t.end());
  sys.DifferenceJacobian(t);
  differences.resize(sys.Unknowns(), sys.Unknowns());
  differences.setFromTriplets(t.begin(), t.end());
}

EquilibriumReport RelaxNewton(Mesh& m, const EquilibriumOptions& o, int maxIterations)
{
  const auto t0 = std::chrono::steady_clock::now();
  GlobalSystem sys(m, o.gamma);
  const int n = sys.Unknowns();
  const SerialScope threads(n < ParallelUnknowns);
  EquilibriumReport r = Measure(m, o);
  r.failure = CheckSolvable(m, o);
  if (!r.failure.empty())
  {
    r.converged = false;
    return r;
  }
  double lambda = 1e-6;
  Eigen::VectorXd res = sys.Residual();
  auto worst = [&]() {
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < res.size(); ++i)
    {
      if (!std::isfinite(res[i]))
      {
        return Cat("not finite: ", sys.Place(static_cast<int>(i)));
      }
      if (std::abs(res[i]) > std::abs(res[k]))
      {
        k = i;
      }
    }
    return Cat("largest residual ", res.size() ? res[k] : 0.0, " in ",
      res.size() ? sys.Place(static_cast<int>(k)) : std::string("nothing"));
  };
  if (!std::isfinite(res.norm()))
  {
    r.failure = Cat("the start state is not a foam: ", worst());
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<int> bornAt(m.NumberOfFilms(), -1000000);
  std::vector<char> simple(m.NumberOfFaces(), 0);
  // A film flips only once it has been seen shrinking: films that are short in the start but
  // lengthen on the way to equilibrium stay.
  std::vector<double> lastLength(m.NumberOfFilms());
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    lastLength[e] = std::hypot(c.x, c.y);
  }
  std::vector<int> flipsOf(m.NumberOfFilms(), 0);
  std::vector<int> shrinks(m.NumberOfFilms(), 0);
  int flips = 0, refused = 0, flipBacks = 0, repairs = 0;
  // A T1 of film e that leaves its four cells simple loops (undone and retried at half and
  // double length otherwise).
  auto tryFlip = [&](Index e) {
    const Index around[4] = { m.Face(2 * e), m.Face(2 * e + 1),
      m.Face(m.NextAround(m.NextAround(2 * e))), m.Face(m.NextAround(m.NextAround(2 * e + 1))) };
    for (double scale : { 1.0, 0.5, 2.0 })
    {
      const Mesh before = m;
      if (T1Flip(m, e, scale * o.t1Length * o.t1Distance) != T1Refusal::Done)
      {
        return false;
      }
      bool simpleCells = true;
      for (Index f : around)
      {
        simpleCells = simpleCells && (m.IsGhost(f) || std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi);
      }
      if (simpleCells)
      {
        lastLength[e] = scale * o.t1Length * o.t1Distance;
        shrinks[e] = 0;
        return true;
      }
      m = before; // that flip would tangle the cells: undo it
    }
    return false;
  };
#ifdef FOAMVTK_HAVE_CHOLMOD
  // SuiteSparse's supernodal Cholesky: far faster than the simplicial one at 10^4 cells. Its
  // numeric phase starts OpenMP regions of CHOLMOD_OMP_NUM_THREADS (4 in Debian's build) threads
  // per supernode, which costs more than the factorization itself on small systems (a third of a
  // 300-cell coarsening run went to waking threads): those get the simplicial one (measured: the
  // supernodal one is 1.25 times faster at 1,000 cells, the simplicial one 1.4 times at 300).
  struct Cholmod : Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower>
  {
    /** Bytes of the analysed factor: its values and row indices (supernodal: as allocated). */
    double FactorBytes()
    {
      const cholmod_factor* f = this->m_cholmodFactor;
      if (f && f->is_super)
      {
        return 8.0 * static_cast<double>(f->xsize) + 8.0 * static_cast<double>(f->ssize);
      }
      return 12.0 * this->cholmod().lnz;
    }
  };
  Cholmod ldlt;
  ldlt.setMode(n < SupernodalUnknowns ? Eigen::CholmodSimplicialLLt : Eigen::CholmodSupernodalLLt);
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
#endif
  NormalEquations normal;
  std::vector<double> diagonal(n), saved(n);
  bool patternChanged = true;
  double lastRatio = 1.0; // residual norm after / before the last accepted step
  int it = 0;
  for (; it < maxIterations && !r.converged; ++it)
  {
    if (patternChanged)
    {
      // Topology changed (a flip, a repair) or the first iteration: new patterns and analysis.
      normal.Analyse(sys);
    }
    if (o.analyticJacobian)
    {
      normal.FillJacobian(sys);
    }
    else
    {
      sys.DifferenceJacobian(triplets);
      if (!normal.SetJacobian(triplets))
      {
        r.failure = "internal error: a difference quotient outside the closed-form pattern";
        break;
      }
    }
    const Eigen::VectorXd g = normal.J.transpose() * res;
    const double n0 = res.norm();
#pragma omp parallel for schedule(static)
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      simple[f] = !m.IsGhost(f) && std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi;
    }
    // Takes the step dz if it keeps the films and cells valid and lowers the residual norm;
    // otherwise restores the state.
    auto attempt = [&](const Eigen::VectorXd& dz) {
      for (int i = 0; i < n; ++i)
      {
        saved[i] = sys.Get(i);
        sys.Set(i, saved[i] + dz[i]);
      }
      bool inside = true;
      for (Index e = 0; e < m.NumberOfFilms() && inside; ++e)
      {
        inside = std::abs(m.bulges[e]) < Pi;
      }
      // A step may not make a simple cell's boundary loop (winding other than once): such states
      // can meet every equation and still be no foam.
      if (inside)
      {
        int loops = 0;
#pragma omp parallel for schedule(static) reduction(+ : loops)
        for (Index f = 0; f < m.NumberOfFaces(); ++f)
        {
          loops += simple[f] && std::abs(CellTurning(m, f) - 2.0 * Pi) >= Pi;
        }
        inside = loops == 0;
      }
      if (inside)
      {
        Eigen::VectorXd res1 = sys.Residual();
        const double n1 = res1.norm();
        if (std::isfinite(n1) && n1 < n0)
        {
          res.swap(res1);
          lastRatio = n1 / n0;
          return true;
        }
      }
      for (int i = 0; i < n; ++i)
      {
        sys.Set(i, saved[i]);
      }
      return false;
    };
    // The damped matrix keeps one pattern for every lambda: factorize it with the analysis of its
    // topology.
    normal.Product();
    Eigen::SparseMatrix<double>& A = normal.A;
    double* value = A.valuePtr();
    for (int i = 0; i < n; ++i)
    {
      diagonal[i] = value[normal.Diagonal(i)];
    }
    if (patternChanged)
    {
      ldlt.analyzePattern(A);
      patternChanged = false;
#ifdef FOAMVTK_HAVE_CHOLMOD
      // The factor alone: the Jacobian, J^T J and their patterns come on top (about a quarter
      // more at 10^4 cells).
      const double factorBytes = ldlt.FactorBytes();
      if (o.maxFactorBytes > 0.0 && factorBytes > o.maxFactorBytes)
      {
        r.failure = Cat("the factorization of ", n, " unknowns would need ",
          std::round(factorBytes / 1048576.0), " MiB, more than the limit of ",
          std::round(o.maxFactorBytes / 1048576.0), " MiB");
        r.stoppedByLimit = true;
        break;
      }
#endif
    }
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries)
    {
      for (int i = 0; i < n; ++i)
      {
        value[normal.Diagonal(i)] = diagonal[i] + lambda * (1.0 + diagonal[i]);
      }
      ldlt.factorize(A);
      if (ldlt.info() != Eigen::Success)
      {
        lambda *= 10.0;
        continue;
      }
      accepted = attempt(ldlt.solve(-g));
      // A step that cut the residual well says the linear model is good: much less damping
      // (Marquardt's scaling damps the soft modes around short films strongly, and a slow
      // decrease of lambda turned quadratic convergence into a linear one with ratio 0.1-0.2).
      const double cut = lastRatio < 0.1 ? 1e-3 : (lastRatio < 0.5 ? 0.1 : 0.5);
      lambda = accepted ? std::max(lambda * cut, 1e-12) : 10.0 * lambda;
    }
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      m.WrapJunction(v);
    }
    if (o.t1Distance > 0.0)
    {
      bool flipped = false;
      for (Index e = 0; e < m.NumberOfFilms(); ++e)
      {
        const Vec2 c = m.Chord(2 * e);
        const double length = std::hypot(c.x, c.y);
        shrinks[e] = length < lastLength[e] ? shrinks[e] + 1 : 0;
        const bool shrinking = shrinks[e] >= 2;
        lastLength[e] = length;
        // Only films that are short and were seen shrinking in two successive iterations: a short
        // film of the start that the relaxation lengthens is left alone. Hysteresis: a film that a
        // flip made flips back only below half the distance, and only once.
        const double threshold = flipsOf[e] > 0 ? 0.5 * o.t1Distance : o.t1Distance;
        if (length >= threshold || !shrinking || it - bornAt[e] < o.t1Cooldown)
        {
          continue;
        }
        if (flipsOf[e] >= 2)
        {
          // It flipped and flipped back: it stays (no film flips back and forth).
          ++refused;
          bornAt[e] = it;
          continue;
        }
        bornAt[e] = it;
        const bool done = tryFlip(e);
        if (done)
        {
          ++flips;
          flipBacks += flipsOf[e]++ > 0;
          flipped = true;
        }
        else
        {
          ++refused;
        }
      }
      if (flipped)
      {
        patternChanged = true;
        res = sys.Residual();
        lambda = std::max(lambda, 1e-6);
        accepted = true;
      }
    }
    r = Measure(m, o);
    r.t1Flips = flips;
    r.t1Refused = refused;
    r.t1FlipBacks = flipBacks;
    if (o.maxSeconds > 0.0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.maxSeconds)
    {
      r.failure = Cat("time limit reached; ", LargestErrors(m, o));
      r.stoppedByLimit = true;
      ++it;
      break;
    }
    if (!accepted && o.t1Distance > 0.0 && repairs < 20)
    {
      // Stuck (films crossing, a cell folded over its neighbours): repair the junction with the
      // largest angle error by flipping its shortest film that may flip, or else by
      // straightening its films, and go on.
      Index worstJunction = None;
      double worstAngle = -1.0;
      for (Index v = 0; v < m.NumberOfJunctions(); ++v)
      {
        double a[3];
        JunctionAngles(m, v, a);
        for (double x : a)
        {
          const double d = std::isfinite(x) ? std::abs(x - TwoPiOverThree) : 1e300;
          if (d > worstAngle)
          {
            worstAngle = d;
            worstJunction = v;
          }
        }
      }
      std::vector<std::pair<double, Index>> films;
      Index h = m.junctions[worstJunction].halfEdge;
      for (int k = 0; k < 3; ++k)
      {
        const Vec2 c = m.Chord(h);
        films.emplace_back(std::hypot(c.x, c.y), Mesh::FilmOf(h));
        h = m.NextAround(h);
      }
      std::sort(films.begin(), films.end());
      bool repaired = false;
      for (const auto& [length, e] : films)
      {
        (void)length;
        if (flipsOf[e] < 2 && tryFlip(e))
        {
          ++flips;
          flipBacks += flipsOf[e]++ > 0;
          bornAt[e] = it;
          repaired = true;
          break;
        }
      }
      if (!repaired)
      {
        for (const auto& [length, e] : films)
        {
          (void)length;
          repaired = repaired || m.bulges[e] != 0.0;
          m.bulges[e] = 0.0;
        }
      }
      if (repaired)
      {
        patternChanged = true;
        ++repairs;
        res = sys.Residual();
        lambda = 1e-6;
        r = Measure(m, o);
        r.t1Flips = flips;
        r.t1Refused = refused;
        r.t1FlipBacks = flipBacks;
        continue;
      }
    }
    if (!accepted)
    {
      r.failure = Cat("no step lowers the residual (", worst(), "); ", LargestErrors(m, o));
      break;
    }
  }
  r.sweeps = it;
  if (!r.converged && r.failure.empty())
  {
    r.failure = Cat("iteration limit reached; ", LargestErrors(m, o));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

} // namespace foam
