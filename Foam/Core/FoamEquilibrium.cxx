#include "FoamEquilibrium.h"

#include "FoamGeometry.h"
#include "FoamLinearSolver.h"
#include "FoamNewtonSystem.h"
#include "FoamText.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace foam
{

void EquilibriumReport::AddWork(const EquilibriumReport& part)
{
  this->sweeps += part.sweeps;
  this->seconds += part.seconds;
  this->factorizations += part.factorizations;
  this->analyses += part.analyses;
  this->chordSteps += part.chordSteps;
  this->chordStepsAfterFlips += part.chordStepsAfterFlips;
  this->regionalSteps += part.regionalSteps;
  this->inertiaFreeSteps += part.inertiaFreeSteps;
  this->patches += part.patches;
  this->patchFactorizations += part.patchFactorizations;
  this->residualPatches += part.residualPatches;
  this->patchRepairs += part.patchRepairs;
}

void EquilibriumReport::AddFlips(const EquilibriumReport& part)
{
  this->t1Flips += part.t1Flips;
  this->t1Refused += part.t1Refused;
  this->t1FlipBacks += part.t1FlipBacks;
  this->t1Batches += part.t1Batches;
  this->t2Removals += part.t2Removals;
  this->lensRemovals += part.lensRemovals;
  this->t1LargestConvergedBatch = std::max(this->t1LargestConvergedBatch, part.t1LargestConvergedBatch);
}

void EquilibriumReport::ClearWorkAndFlips()
{
  this->sweeps = this->factorizations = this->analyses = this->patches = this->chordSteps = 0;
  this->chordStepsAfterFlips = this->regionalSteps = this->inertiaFreeSteps = 0;
  this->patchFactorizations = this->residualPatches = this->patchRepairs = 0;
  this->seconds = 0.0;
  this->t1Flips = this->t1Refused = this->t1FlipBacks = this->t1Batches = 0;
  this->t1LargestConvergedBatch = 0;
  this->t2Removals = this->lensRemovals = 0;
}

std::string EquilibriumReport::ToString() const
{
  return Cat(this->converged ? "converged" : "not converged", " after ", this->sweeps,
    this->gaussSeidel ? " sweeps in " : " iterations in ", this->seconds, " s; area error max ", this->maxAreaError, " mean ",
    this->meanAreaError, "; angle error max ", this->maxAngleError, " deg mean ",
    this->meanAngleError, " deg; Laplace ", this->maxLaplaceError, "; turning ",
    this->maxTurningError, "; energy ", this->energy,
    "; T1 flips ", this->t1Flips, " (", this->t1Refused, " refused, ", this->t1FlipBacks,
    " flipped back, ", this->t1Batches, " batches); ",
    this->t2Removals + this->lensRemovals > 0
      ? Cat(this->t2Removals, " three-sided and ", this->lensRemovals, " two-sided cells vanished; ")
      : std::string(), this->factorizations, " factorizations",
    this->patches > 0 ? Cat(" (and ", this->patchFactorizations, " of ", this->patches, " patches", this->residualPatches > 0 ? Cat(", ", this->residualPatches, " of them residual patches kept") : std::string(),
                        this->patchRepairs > 0 ? Cat(", ", this->patchRepairs, " repairs where one was refused") : std::string(), ")") : std::string(),
    this->inertiaFreeSteps > 0 ? Cat(" (", this->inertiaFreeSteps, " steps at a wrong inertia)")
                               : std::string(),
    this->fallback ? " (Levenberg-Marquardt after the saddle point failed)" : "",
    this->stages > 0 ? Cat(" (the targets in ", this->stages, " stages after the saddle point failed)") : std::string(),
    this->startEstimated ? "; start pressures and arcs from the cells' turning" : "",
    this->failure.empty() ? "" : "; " + this->failure);
}

std::string LargestErrors(const Mesh& m)
{
  double worstArea = -1.0, worstAngle = -1.0;
  Index cell = None, junction = None;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      double e = std::abs(AreaResidual(m, f));
      e = std::isfinite(e) ? e : 1e300;
      if (e > worstArea)
      {
        worstArea = e;
        cell = f;
      }
    }
  }
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    double a[3];
    JunctionAngles(m, v, a);
    for (double x : a)
    {
      double e = std::abs(x - TwoPiOverThree) * 180.0 / Pi;
      e = std::isfinite(e) ? e : 1e300;
      if (e > worstAngle)
      {
        worstAngle = e;
        junction = v;
      }
    }
  }
  std::string s;
  if (cell != None)
  {
    s = Cat("largest area error ", worstArea, " at cell ", cell, " (BubbleId ", m.cells[cell].id, ")");
  }
  if (junction != None)
  {
    const Vec2 p = m.junctions[junction].pos;
    s += Cat(s.empty() ? "" : ", ", "largest angle error ", worstAngle, " deg at junction ",
      junction, " (", p.x, ", ", p.y, ")");
  }
  return s;
}

std::string CheckSolvable(const Mesh& m, const SolveOptions& o)
{
  if (!(o.gamma > 0.0) || !std::isfinite(o.gamma))
  {
    return "gamma must be positive and finite";
  }
  if (m.IsPeriodic())
  {
    double targets = 0.0;
    for (const Cell& c : m.cells)
    {
      targets += c.targetArea;
    }
    const double box = m.lx * m.ly;
    if (!(std::abs(targets - box) <= 1e-12 * box))
    {
      return Cat("the target areas add up to ", targets, " but the periodic rectangle has area ",
        box, ": no equilibrium can meet them");
    }
  }
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    const Vec2 p = m.junctions[v].pos;
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      return Cat("junction ", v, " has a position that is not finite");
    }
  }
  for (const Cell& c : m.cells)
  {
    if (!std::isfinite(c.pressure))
    {
      return Cat("cell with BubbleId ", c.id, " has a pressure that is not finite");
    }
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    if (!(std::abs(m.bulges[e]) < Pi))
    {
      return Cat("film ", e, " between junctions ", m.Origin(2 * e), " and ", m.Dest(2 * e),
        " has a bulge outside (-pi, pi)");
    }
  }
  return std::string();
}

EquilibriumReport Measure(const Mesh& m, const SolveOptions& o)
{
  EquilibriumReport r;
  double sumArea = 0.0;
  Index cells = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const double e = std::abs(AreaResidual(m, f));
    r.maxAreaError = std::max(r.maxAreaError, std::isfinite(e) ? e : 1e300);
    sumArea += std::isfinite(e) ? e : 1e300;
    ++cells;
  }
  r.meanAreaError = cells ? sumArea / cells : 0.0;
  double sumAngle = 0.0;
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    double a[3];
    JunctionAngles(m, v, a);
    for (double x : a)
    {
      const double e = std::abs(x - TwoPiOverThree) * 180.0 / Pi;
      r.maxAngleError = std::max(r.maxAngleError, std::isfinite(e) ? e : 1e300);
      sumAngle += std::isfinite(e) ? e : 1e300;
    }
  }
  r.meanAngleError = m.NumberOfJunctions() ? sumAngle / (3.0 * m.NumberOfJunctions()) : 0.0;
  double length = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 c = m.Chord(2 * e);
    const double s = ArcLength(m.bulges[e], Norm(c));
    length += std::isfinite(s) ? s : 1e300;
    const double l = std::abs(LaplaceResidual(m, 2 * e, o.gamma));
    r.maxLaplaceError = std::max(r.maxLaplaceError, std::isfinite(l) ? l : 1e300);
  }
  r.energy = std::min(2.0 * o.gamma * length, 1e300);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      const double t = std::abs(TurningResidual(m, f, o.gamma)) / (2.0 * o.gamma);
      r.maxTurningError = std::max(r.maxTurningError, std::isfinite(t) ? t : 1e300);
    }
  }
  r.converged = r.maxAreaError <= o.areaTolerance &&
    r.maxAngleError * Pi / 180.0 <= o.angleTolerance && r.maxLaplaceError <= o.angleTolerance &&
    r.maxTurningError <= o.turningTolerance;
  return r;
}

int BulgesFromPressures(Mesh& m, double gamma)
{
  int impossible = 0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Index h = 2 * e;
    const Vec2 c = m.Chord(h);
    const double L = Norm(c);
    const double dp = m.cells[m.Face(h)].pressure - m.cells[m.Face(Mesh::Twin(h))].pressure;
    double s = L * dp / (4.0 * gamma);
    if (std::abs(s) > 1.0)
    {
      ++impossible;
      s = s > 0 ? 1.0 : -1.0;
    }
    const double minor = std::asin(s);
    const bool major = std::abs(m.bulges[e]) > Pi / 2;
    m.bulges[e] = major ? (s >= 0 ? Pi - minor : -Pi - minor) : minor;
  }
  return impossible;
}

bool EqualPressures(const Mesh& m)
{
  const Index first = m.IsGhost(0) ? 1 : 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f) && m.cells[f].pressure != m.cells[first].pressure)
    {
      return false;
    }
  }
  return true;
}

namespace
{
/** Newton on every cell's turning identity in its bulges, sum_h theta_h(p) = pi (6 - n) / 6 with
 *  sin(theta_h) = L_h (p_f - p_g) / (4 gamma), over the pressures of `column` (from the held
 *  cell's pressure; each step halved until no film passes the semicircle and |F| falls; the Jacobian a graph
 *  Laplacian weighted by L / (4 gamma cos theta), Eigen's LDL^T). True when the root mean square
 *  of F fell below 1e-10 rad; the pressures are then set, and the arcs from them. */
bool TurningPressuresByNewton(Mesh& estimate, double gamma, const std::vector<int>& column, int n)
{
  const Index faces = estimate.NumberOfFaces();
  std::vector<double> chord(estimate.NumberOfFilms());
  std::vector<char> major(estimate.NumberOfFilms());
  for (Index e = 0; e < estimate.NumberOfFilms(); ++e)
  {
    const Vec2 c = estimate.Chord(2 * e);
    chord[e] = Norm(c);
    major[e] = std::abs(estimate.bulges[e]) > Pi / 2;
  }
  // theta of half-edge h (face f on its left) and d theta / d (p_f - p_g). A major arc (the outer
  // film of a lens, which straight-film starts keep curved) keeps its bulge: beyond the
  // semicircle theta falls as the pressure difference grows, and at equal pressures it would be
  // a full circle.
  auto theta = [&](Index h, double& slope) {
    const Index e = Mesh::FilmOf(h);
    if (major[e])
    {
      slope = 0.0;
      return estimate.Bulge(h);
    }
    const double x = chord[e] * (estimate.cells[estimate.Face(h)].pressure -
                       estimate.cells[estimate.Face(Mesh::Twin(h))].pressure) / (4.0 * gamma);
    if (!(std::abs(x) < 1.0))
    {
      slope = 0.0;
      return std::numeric_limits<double>::quiet_NaN();
    }
    slope = chord[e] / (4.0 * gamma * std::sqrt(1.0 - x * x));
    return std::asin(x);
  };
  auto residual = [&](Eigen::VectorXd& F, std::vector<Eigen::Triplet<double>>* J) {
    for (Index f = 0; f < faces; ++f)
    {
      const int row = column[f];
      if (row < 0)
      {
        continue;
      }
      const Index start = estimate.cells[f].halfEdge;
      Index h = start;
      int sides = 0;
      double sum = 0.0;
      do
      {
        ++sides;
        const Index g = estimate.Face(Mesh::Twin(h));
        if (g != f)
        {
          double slope = 0.0;
          sum += theta(h, slope);
          if (J)
          {
            J->emplace_back(row, row, slope);
            if (column[g] >= 0)
            {
              J->emplace_back(row, column[g], -slope);
            }
          }
        }
        h = estimate.Next(h);
      } while (h != start);
      F[row] = sum - Pi * (6.0 - sides) / 6.0;
    }
    return F.allFinite() ? F.norm() : std::numeric_limits<double>::infinity();
  };
  // From equal pressures: every unknown at the held cell's (the ghost's may differ from the
  // cells' on a straightened network), so that the first step is the linearised identity's.
  double heldPressure = 0.0;
  for (Index f = 0; f < faces; ++f)
  {
    if (column[f] < 0)
    {
      heldPressure = estimate.cells[f].pressure; // the one held cell
    }
  }
  for (Index f = 0; f < faces; ++f)
  {
    if (column[f] >= 0)
    {
      estimate.cells[f].pressure = heldPressure;
    }
  }
  Eigen::VectorXd F(n), trialF(n);
  // The Jacobian is symmetric positive definite (a Laplacian with the held cell's pressure
  // fixed): the default back-end for such matrices, CHOLMOD's supernodal Cholesky where it is
  // built (measured on a raw 10^6-cell network: 10 steps in 60 s, where Eigen's simplicial
  // LDL^T had not finished after 12 minutes; at 10^5 cells 3.0 against 3.5 s).
  SymmetricMatrix jacobian(n, n);
  std::unique_ptr<LinearSolver> solver =
    MakeLinearSolver(MatrixKind::PositiveDefinite, LinearBackend::Auto);
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> saved(faces);
  const double converged = 1e-10 * std::sqrt(static_cast<double>(n));
  double norm = residual(F, nullptr);
  const auto began = std::chrono::steady_clock::now();
  int steps = 0;
  for (int it = 0; solver && it < 30 && !(norm <= converged); ++it)
  {
    entries.clear();
    residual(F, &entries);
    // Its lower triangle, as the back-ends take it.
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                    [](const Eigen::Triplet<double>& t) { return t.row() < t.col(); }),
      entries.end());
    jacobian.setFromTriplets(entries.begin(), entries.end());
    if ((it == 0 && solver->Analyse(jacobian, 0.0) != LinearStatus::Ok) ||
      solver->Factorize(jacobian) != LinearStatus::Ok)
    {
      break;
    }
    Eigen::VectorXd step = -F;
    if (!solver->Solve(step) || !step.allFinite())
    {
      break;
    }
    ++steps;
    for (Index f = 0; f < faces; ++f)
    {
      saved[f] = estimate.cells[f].pressure;
    }
    bool accepted = false;
    for (double alpha = 1.0; alpha > 1e-6 && !accepted; alpha *= 0.5)
    {
      for (Index f = 0; f < faces; ++f)
      {
        estimate.cells[f].pressure = column[f] >= 0 ? saved[f] + alpha * step[column[f]] : saved[f];
      }
      const double trial = residual(trialF, nullptr);
      if (trial < norm)
      {
        accepted = true;
        norm = trial;
      }
    }
    if (!accepted)
    {
      for (Index f = 0; f < faces; ++f)
      {
        estimate.cells[f].pressure = saved[f];
      }
      break;
    }
  }
  if (TraceNewton())
  {
    std::fprintf(stderr, "start estimate: %d unknowns, %d steps, %.3g s, rms %.3g (%s)\n", n,
      steps, std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(),
      norm / std::sqrt(static_cast<double>(n)), solver ? solver->Name().c_str() : "no solver");
  }
  if (!(norm <= converged))
  {
    return false;
  }
  // The arcs from the pressures; the major arcs keep their bulges, as in the identities solved.
  const std::vector<double> start = estimate.bulges;
  BulgesFromPressures(estimate, gamma);
  for (Index e = 0; e < estimate.NumberOfFilms(); ++e)
  {
    if (major[e])
    {
      estimate.bulges[e] = start[e];
    }
  }
  return true;
}
} // namespace

bool EstimateStartPressures(Mesh& m, double gamma)
{
  // Unknowns: every real cell's pressure but the held one's.
  const Index faces = m.NumberOfFaces();
  const Index held = m.IsPeriodic() ? faces - 1 : m.ghost;
  std::vector<int> column(faces, -1);
  int n = 0;
  for (Index f = 0; f < faces; ++f)
  {
    column[f] = f == held ? -1 : n++;
  }
  if (n == 0 || !(gamma > 0.0))
  {
    return false;
  }
  SolveOptions o;
  o.gamma = gamma;
  const double before = Measure(m, o).meanAngleError;
  Mesh estimate = m;
  if (!TurningPressuresByNewton(estimate, gamma, column, n) || !(Measure(estimate, o).meanAngleError < 0.5 * before))
  {
    return false;
  }
  m = std::move(estimate);
  return true;
}

double TurningResidual(const Mesh& m, Index f, double gamma)
{
  double sum = 0.0;
  int n = 0;
  const Index start = m.cells[f].halfEdge;
  Index h = start;
  do
  {
    const Vec2 c = m.Chord(h);
    const double s = ArcLength(m.Bulge(h), Norm(c));
    sum += (m.cells[f].pressure - m.cells[m.Face(Mesh::Twin(h))].pressure) * s;
    ++n;
    h = m.Next(h);
  } while (h != start);
  return sum - 2.0 * gamma * (2.0 * Pi - n * Pi / 3.0);
}

namespace
{
using BlockVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
using BlockMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;

/** One junction's block: unknowns, their scales, and the equations around it. */
class JunctionBlock
{
public:
  JunctionBlock(Mesh& m, Index v, const GaussSeidelOptions& o)
    : M(m)
    , V(v)
    , O(o)
  {
    Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k)
    {
      this->H[k] = h;
      this->F[k] = m.Face(h);
      h = m.NextAround(h);
    }
    this->Cells = 0;
    for (int k = 0; k < 3; ++k)
    {
      if (!m.IsGhost(this->F[k]))
      {
        this->Real[this->Cells++] = this->F[k];
      }
    }
    this->N = 2 + this->Cells + 3;
  }

  int Size() const { return this->N; }

  BlockVector Get() const
  {
    BlockVector z(this->N);
    z[0] = this->M.junctions[this->V].pos.x;
    z[1] = this->M.junctions[this->V].pos.y;
    for (int c = 0; c < this->Cells; ++c)
    {
      z[2 + c] = this->M.cells[this->Real[c]].pressure / this->O.gamma;
    }
    for (int k = 0; k < 3; ++k)
    {
      z[2 + this->Cells + k] = this->M.Bulge(this->H[k]);
    }
    return z;
  }

  void Set(const BlockVector& z)
  {
    this->M.junctions[this->V].pos = { z[0], z[1] };
    for (int c = 0; c < this->Cells; ++c)
    {
      this->M.cells[this->Real[c]].pressure = z[2 + c] * this->O.gamma;
    }
    for (int k = 0; k < 3; ++k)
    {
      this->M.SetBulge(this->H[k], z[2 + this->Cells + k]);
    }
  }

  /** Scale of each unknown, for the difference steps. */
  double Scale(int i) const
  {
    if (i < 2)
    {
      // A fraction of the shortest film at the junction.
      double shortest = 1.0;
      for (int k = 0; k < 3; ++k)
      {
        const Vec2 c = this->M.Chord(this->H[k]);
        shortest = std::min(shortest, Norm(c));
      }
      return std::max(shortest, 1e-6);
    }
    return 1.0;
  }

  BlockVector Residual() const
  {
    BlockVector r(this->N);
    for (int c = 0; c < this->Cells; ++c)
    {
      r[c] = AreaResidual(this->M, this->Real[c]);
    }
    double a[3];
    JunctionAngles(this->M, this->V, a);
    r[this->Cells] = a[0] - TwoPiOverThree;
    r[this->Cells + 1] = a[1] - TwoPiOverThree;
    for (int k = 0; k < 3; ++k)
    {
      r[this->Cells + 2 + k] = LaplaceResidual(this->M, this->H[k], this->O.gamma);
    }
    return r;
  }

  /** Central-difference Jacobian, each column's step halved until two estimates agree. */
  BlockMatrix Jacobian(const BlockVector& z)
  {
    BlockMatrix J(this->N, this->N);
    BlockVector zp = z, zm = z;
    for (int j = 0; j < this->N; ++j)
    {
      double step = this->O.jacobianStep * this->Scale(j);
      auto column = [&](double s) {
        zp = z;
        zm = z;
        zp[j] += s;
        zm[j] -= s;
        this->Set(zp);
        const BlockVector rp = this->Residual();
        this->Set(zm);
        const BlockVector rm = this->Residual();
        return BlockVector((rp - rm) / (2.0 * s));
      };
      BlockVector previous = column(step);
      for (int halving = 0; halving < 20; ++halving)
      {
        step *= 0.5;
        const BlockVector current = column(step);
        const double diff = (current - previous).norm();
        previous = current;
        if (diff <= this->O.jacobianAgreement * std::max(current.norm(), 1e-12))
        {
          break;
        }
      }
      J.col(j) = previous;
    }
    this->Set(z);
    return J;
  }

  /** One Newton step on the block, by SVD; keeps the step only if it lowers the residual. */
  bool Solve()
  {
    const BlockVector z = this->Get();
    const BlockVector r0 = this->Residual();
    const double n0 = r0.norm();
    if (!std::isfinite(n0))
    {
      return false;
    }
    if (n0 == 0.0)
    {
      return true;
    }
    const BlockMatrix J = this->Jacobian(z);
    Eigen::JacobiSVD<BlockMatrix> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(1e-12);
    BlockVector dz = svd.solve(-r0);
    // Keep films valid: bulges inside (-pi, pi).
    for (double scale = 1.0; scale > 1.0 / 64.0; scale *= 0.5)
    {
      BlockVector z1 = z + scale * dz;
      bool inside = true;
      for (int k = 0; k < 3; ++k)
      {
        inside = inside && std::abs(z1[2 + this->Cells + k]) < Pi * (1.0 - 1e-9);
      }
      if (!inside)
      {
        continue;
      }
      this->Set(z1);
      const double n1 = this->Residual().norm();
      if (std::isfinite(n1) && n1 < n0)
      {
        return true;
      }
    }
    this->Set(z);
    return true;
  }

private:
  Mesh& M;
  Index V;
  const GaussSeidelOptions& O;
  Index H[3];
  Index F[3];
  Index Real[3];
  int Cells = 0;
  int N = 0;
};

} // namespace

std::vector<std::vector<Index>> ColourJunctions(const Mesh& m)
{
  // Greedy colouring of the graph "shares a real cell", junctions in index order.
  const Index nv = m.NumberOfJunctions();
  std::vector<int> colour(nv, -1);
  std::vector<Index> used; // colour -> the last junction that saw it taken
  std::vector<std::vector<Index>> out;
  for (Index v = 0; v < nv; ++v)
  {
    Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k, h = m.NextAround(h))
    {
      const Index f = m.Face(h);
      if (m.IsGhost(f))
      {
        continue;
      }
      const Index start = m.cells[f].halfEdge;
      Index g = start;
      do
      {
        const int c = colour[m.Origin(g)];
        if (c >= 0)
        {
          used[c] = v;
        }
        g = m.Next(g);
      } while (g != start);
    }
    int c = 0;
    while (c < static_cast<int>(used.size()) && used[c] == v)
    {
      ++c;
    }
    if (c == static_cast<int>(used.size()))
    {
      used.push_back(None);
      out.emplace_back();
    }
    colour[v] = c;
    out[c].push_back(v);
  }
  return out;
}

EquilibriumReport RelaxGaussSeidel(Mesh& m, const GaussSeidelOptions& o)
{
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  EquilibriumReport r = Measure(m, o);
  r.gaussSeidel = true;
  r.failure = CheckSolvable(m, o);
  if (!r.failure.empty())
  {
    r.converged = false;
    r.seconds = elapsed();
    return r;
  }
  double meanPressure = 0.0;
  for (const Cell& c : m.cells)
  {
    meanPressure += c.pressure / m.NumberOfFaces();
  }
  r = Measure(m, o);
  r.gaussSeidel = true;
  // The coloured variant: junctions that share no real cell share no unknown and read none of
  // each other's, so the blocks of one colour are solved at once (in parallel) and in any order.
  std::vector<std::vector<Index>> colours;
  if (o.coloured)
  {
    colours = ColourJunctions(m);
  }
  else
  {
    colours.emplace_back(m.NumberOfJunctions());
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      colours[0][v] = v;
    }
  }
  while (!r.converged && r.sweeps < o.maxSweeps)
  {
    Index failed = None;
    for (const std::vector<Index>& colour : colours)
    {
      const Index count = static_cast<Index>(colour.size());
      if (o.coloured)
      {
#pragma omp parallel for schedule(dynamic, 16) if (count >= 64)
        for (Index k = 0; k < count; ++k)
        {
          const Index v = colour[k];
          JunctionBlock block(m, v, o);
          if (!block.Solve())
          {
#pragma omp critical(FoamGaussSeidelFailure)
            failed = failed == None ? v : std::min(failed, v);
          }
          m.WrapJunction(v);
        }
      }
      else
      {
        for (Index k = 0; k < count && failed == None; ++k)
        {
          const Index v = colour[k];
          JunctionBlock block(m, v, o);
          if (!block.Solve())
          {
            failed = v;
            break;
          }
          m.WrapJunction(v);
        }
      }
      if (failed != None)
      {
        const int sweeps = r.sweeps;
        r = Measure(m, o);
        r.gaussSeidel = true;
        r.sweeps = sweeps;
        const Vec2 p = m.junctions[failed].pos;
        r.failure = Cat("the equations at junction ", failed, " (", p.x, ", ", p.y,
          ") are not finite (a film collapsed or an arc is impossible there)");
        r.seconds = elapsed();
        return r;
      }
    }
    if (m.IsPeriodic())
    {
      // Pressures are defined up to a constant: keep their mean.
      double mean = 0.0;
      for (const Cell& c : m.cells)
      {
        mean += c.pressure;
      }
      const double shift = meanPressure - mean / m.NumberOfFaces();
      for (Cell& c : m.cells)
      {
        c.pressure += shift;
      }
    }
    const int sweeps = r.sweeps + 1;
    r = Measure(m, o);
    r.gaussSeidel = true;
    r.sweeps = sweeps;
    if (o.maxSeconds > 0.0 && elapsed() > o.maxSeconds)
    {
      r.failure = Cat("time limit reached; ", LargestErrors(m));
      r.stoppedByLimit = true;
      break;
    }
  }
  if (!r.converged && r.failure.empty())
  {
    r.failure = Cat("sweep limit reached; ", LargestErrors(m));
  }
  r.seconds = elapsed();
  return r;
}

} // namespace foam
