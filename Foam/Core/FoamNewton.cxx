#include "FoamNewton.h"

#include "FoamGeometry.h"
#include "FoamText.h"
#include "FoamTopology.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef FOAMVTK_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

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
   * chord's direction turned by minus the bulge), Laplace residuals directly.
   */
  void AnalyticJacobian(std::vector<Eigen::Triplet<double>>& t) const
  {
    const Mesh& m = this->M;
    t.clear();
    auto junctionX = [](Index v) { return 2 * v; };
    // Areas.
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (m.IsGhost(f))
      {
        continue;
      }
      const int row = this->AreaRow(f);
      const double scale = 1.0 / m.cells[f].targetArea;
      const std::vector<Index> hs = m.FaceHalfEdges(f);
      const std::size_t n = hs.size();
      for (std::size_t k = 0; k < n; ++k)
      {
        const Index h = hs[k], before = hs[(k + n - 1) % n];
        const Index v = m.Origin(h);
        // Shoelace: dA/dx_k = (y_{k+1} - y_{k-1}) / 2, dA/dy_k = (x_{k-1} - x_{k+1}) / 2.
        const Vec2 c = m.Chord(h), cb = m.Chord(before);
        t.emplace_back(row, junctionX(v), scale * 0.5 * (c.y + cb.y));
        t.emplace_back(row, junctionX(v) + 1, -scale * 0.5 * (c.x + cb.x));
        // The segment of film h: S(beta, L), beta = Bulge(h).
        const double beta = m.Bulge(h);
        const double L = std::hypot(c.x, c.y);
        if (L > 0.0)
        {
          const double dSdL = beta != 0.0 ? 2.0 * SegmentArea(beta, L) / L : 0.0;
          const Vec2 u = (1.0 / L) * c;
          const Index w = m.Dest(h);
          t.emplace_back(row, junctionX(w), scale * dSdL * u.x);
          t.emplace_back(row, junctionX(w) + 1, scale * dSdL * u.y);
          t.emplace_back(row, junctionX(v), -scale * dSdL * u.x);
          t.emplace_back(row, junctionX(v) + 1, -scale * dSdL * u.y);
          const double sign = (h & 1) ? -1.0 : 1.0;
          t.emplace_back(row, this->FirstBulge + Mesh::FilmOf(h), scale * sign * SegmentAreaDerivative(beta, L));
        }
      }
    }
    // Angles: a_k = phi_k - phi_{k+1} (+ const), phi = direction of the chord - Bulge(h).
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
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
          t.emplace_back(row, junctionX(w), sign * g.x);
          t.emplace_back(row, junctionX(w) + 1, sign * g.y);
          t.emplace_back(row, junctionX(v), -sign * g.x);
          t.emplace_back(row, junctionX(v) + 1, -sign * g.y);
          const double bulgeSign = (he & 1) ? -1.0 : 1.0;
          t.emplace_back(row, this->FirstBulge + Mesh::FilmOf(he), -sign * bulgeSign);
        }
      }
    }
    // Laplace: sin(theta_e) - L (P_left - P_right) / 4, P = p / gamma.
    for (Index e = 0; e < m.NumberOfFilms(); ++e)
    {
      const int row = this->FirstLaplace + e;
      const Index h = 2 * e;
      const Vec2 c = m.Chord(h);
      const double L = std::hypot(c.x, c.y);
      const Index left = m.Face(h), right = m.Face(h + 1);
      const double dP = (m.cells[left].pressure - m.cells[right].pressure) / this->Gamma;
      t.emplace_back(row, this->FirstBulge + e, std::cos(m.bulges[e]));
      if (!m.IsGhost(left))
      {
        t.emplace_back(row, this->CellUnknown[left], -L / 4.0);
      }
      if (!m.IsGhost(right))
      {
        t.emplace_back(row, this->CellUnknown[right], L / 4.0);
      }
      if (L > 0.0)
      {
        const Vec2 u = (1.0 / L) * c;
        const Index a = m.Origin(h), b = m.Dest(h);
        t.emplace_back(row, junctionX(b), -dP / 4.0 * u.x);
        t.emplace_back(row, junctionX(b) + 1, -dP / 4.0 * u.y);
        t.emplace_back(row, junctionX(a), dP / 4.0 * u.x);
        t.emplace_back(row, junctionX(a) + 1, dP / 4.0 * u.y);
      }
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
  std::vector<int> rows;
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
  // SuiteSparse's supernodal Cholesky: far faster than the simplicial one at 10^4 cells.
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> ldlt;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
#endif
  Eigen::Index analysed = -1; // nonzeros of the analysed pattern
  bool patternChanged = true;
  int it = 0;
  for (; it < maxIterations && !r.converged; ++it)
  {
    if (o.analyticJacobian)
    {
      sys.AnalyticJacobian(triplets);
    }
    else
    {
      sys.DifferenceJacobian(triplets);
    }
    Eigen::SparseMatrix<double> J(n, n);
    J.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::SparseMatrix<double> JtJ = Eigen::SparseMatrix<double>(J.transpose()) * J;
    const Eigen::VectorXd g = J.transpose() * res;
    const double n0 = res.norm();
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      simple[f] = !m.IsGhost(f) && std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi;
    }
    bool accepted = false;
    // The damped matrix keeps one pattern for every lambda: analyse it once per iteration.
    Eigen::SparseMatrix<double> A = JtJ;
    std::vector<double> diagonal(n);
    for (int i = 0; i < n; ++i)
    {
      diagonal[i] = JtJ.coeff(i, i);
      A.coeffRef(i, i) = diagonal[i];
    }
    A.makeCompressed();
    std::vector<double*> diagonalOf(n);
    for (int i = 0; i < n; ++i)
    {
      diagonalOf[i] = &A.coeffRef(i, i);
    }
    // The closed-form Jacobian keeps its structural zeros, so its pattern changes only with
    // the topology; differences drop exact zeros, so their pattern is analysed every time.
    if (analysed != A.nonZeros() || patternChanged || !o.analyticJacobian)
    {
      ldlt.analyzePattern(A); // topology changed (a flip, a repair) or the first iteration
      analysed = A.nonZeros();
      patternChanged = false;
    }
    for (int tries = 0; tries < 12 && !accepted; ++tries)
    {
      for (int i = 0; i < n; ++i)
      {
        *diagonalOf[i] = diagonal[i] + lambda * (1.0 + diagonal[i]);
      }
      ldlt.factorize(A);
      if (ldlt.info() != Eigen::Success)
      {
        lambda *= 10.0;
        continue;
      }
      const Eigen::VectorXd dz = ldlt.solve(-g);
      std::vector<double> saved(n);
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
      for (Index f = 0; f < m.NumberOfFaces() && inside; ++f)
      {
        if (simple[f])
        {
          inside = std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi;
        }
      }
      const Eigen::VectorXd res1 = inside ? sys.Residual() : res;
      if (inside && std::isfinite(res1.norm()) && res1.norm() < n0)
      {
        res = res1;
        accepted = true;
        lambda = std::max(lambda / 10.0, 1e-15);
      }
      else
      {
        for (int i = 0; i < n; ++i)
        {
          sys.Set(i, saved[i]);
        }
        lambda *= 10.0;
      }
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
