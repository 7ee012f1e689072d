/**
 * @file FoamEquations.h
 * @brief The equations of the quasi-static equilibrium, in one place: residual rows and their
 * closed-form derivatives, and the Lagrangian of film length at fixed cell areas with its
 * gradient and Hessian. Measure, the paper's Gauss-Seidel and both Newton solvers use them.
 *
 * Equilibrium (FOAM-PHYSICS.md): every film is a circular arc whose curvature obeys
 * Laplace-Young, k = (p_left - p_right) / (2 gamma) for a half-edge with cell "left" on its left;
 * three films meet at 120 degrees at every junction; every real cell has its target area.
 *
 * Two equivalent forms:
 *  - Residual rows (the paper's form; Gauss-Seidel and Levenberg-Marquardt): per real cell its
 *    relative area error (A - A*) / A*; per junction two angle errors (the first two clockwise
 *    angles minus 2 pi / 3); per film its Laplace residual sin(theta) - L (p_left - p_right) /
 *    (4 gamma). The bulge theta is an unknown with its own Laplace equation instead of being
 *    derived from sin(theta) = k L / 2, which cannot tell a minor arc from a major one and whose
 *    derivative is infinite at the semicircle.
 *  - The constrained minimum (the saddle-point Newton solver): the equilibrium minimizes the
 *    energy 2 gamma * (total film length) at fixed cell areas. Its Lagrangian, divided by gamma,
 *    is  L(y, mu) = 2 sum_e l_e(y) - sum_f mu_f (A_f(y) - A*_f) / A*_f  over the positions and
 *    bulges y; the multiplier is mu_f = A*_f (p_f - p_ref) / gamma, p_ref the ghost's pressure
 *    (free) or a reference cell's (periodic). Stationarity in a bulge is exactly Laplace-Young
 *    (2 l' = (mu_l/A*_l - mu_r/A*_r) S' gives sin(theta) = L dp / (4 gamma)); in a junction's
 *    position it is the balance of the three unit tangents, i.e. 120 degrees. Both forms have
 *    the same solutions.
 *
 * Every function of the arc's shape is evaluated without cancellation as theta goes to zero
 * (power series below |theta| = 0.75) and passes smoothly through the semicircle.
 */
#ifndef FoamEquations_h
#define FoamEquations_h

#include "FoamMesh.h"

#include <cmath>
#include <vector>

namespace foam
{

constexpr double TwoPiOverThree = 2.0943951023931954923; // 2 pi / 3

/**
 * The shape functions of an arc of bulge theta: its length is L f(theta), f = theta / sin(theta);
 * the signed area of its segment over the chord is L^2 g(theta) / 8, g = (2 theta - sin 2 theta)
 * / sin^2(theta). With their first and second derivatives.
 */
struct ArcShape
{
  double f = 1.0, df = 0.0, d2f = 1.0 / 3.0;
  double g = 0.0, dg = 4.0 / 3.0, d2g = 0.0;
};
ArcShape ArcShapeOf(double theta);

// ---- Residual rows --------------------------------------------------------------------------

/** The relative area error (A - A*) / A* of real cell f. */
double AreaResidual(const Mesh& mesh, Index f);

/** The three angles at junction v, clockwise from each outgoing film to the next (sum 2 pi). */
void JunctionAngles(const Mesh& mesh, Index v, double angles[3]);

/** The Laplace residual sin(theta) - L (p_left - p_right) / (4 gamma) of half-edge h. */
double LaplaceResidual(const Mesh& mesh, Index h, double gamma);

/**
 * Where each unknown of a residual-row system sits: junction v's x and y at 2v and 2v + 1, then
 * one pressure / gamma per real cell (PressureColumn, -1 for the ghost), then one bulge per film
 * (FirstBulge + e). Rows: the areas of the real cells in the order of their pressures, then two
 * angle rows per junction (FirstAngle + 2v, + 1), then one Laplace row per film (FirstLaplace + e).
 */
struct ResidualLayout
{
  explicit ResidualLayout(const Mesh& mesh);
  std::vector<int> PressureColumn; ///< per face
  std::vector<Index> AreaCell;     ///< per area row: its cell
  int FirstPressure = 0; ///< 2 * junctions
  int FirstBulge = 0;
  int FirstAngle = 0;
  int FirstLaplace = 0;
  int Size = 0;
  int AreaRow(Index f) const { return this->PressureColumn[f] - this->FirstPressure; }
};

/** The value of residual row r (ResidualLayout order). */
double ResidualRow(const Mesh& mesh, const ResidualLayout& layout, double gamma, int r);

/**
 * The closed-form derivatives of one cell's, junction's or film's rows: emit(row, column, value)
 * for every entry, always the same number of them in the same order for a given topology
 * (zero-length films included), so that the pattern depends on the topology alone and the rows
 * of different elements can be filled in parallel.
 *  - Areas: the shoelace and the segment areas S(theta, L).
 *  - Angles: a_k = phi_k - phi_(k+1) + const, phi the direction of the chord minus the bulge.
 *  - Laplace: sin(theta_e) - L (P_left - P_right) / 4 with P = p / gamma.
 */
template <class Emit>
void AreaRowEntries(const Mesh& mesh, const ResidualLayout& layout, Index f, Emit&& emit);
template <class Emit>
void AngleRowEntries(const Mesh& mesh, const ResidualLayout& layout, Index v, Emit&& emit);
template <class Emit>
void LaplaceRowEntries(
  const Mesh& mesh, const ResidualLayout& layout, double gamma, Index e, Emit&& emit);

// ---- The Lagrangian -------------------------------------------------------------------------

/**
 * One film's part of the Lagrangian L / gamma: 2 l_e - w (S_e + the shoelace term of its chord
 * counted in both cells), w = mu_left / A*_left - mu_right / A*_right (the scaled pressure
 * difference (p_left - p_right) / gamma). Its gradient and the lower triangle of its Hessian over
 * the film's five unknowns (x_a, y_a, x_b, y_b, theta), a = Origin(2e), b = Dest(2e): the
 * shoelace part of the gradient depends on where each cell's polygon starts and is left to
 * CellAreaGradient; its Hessian (constant, +-w/2) is included here.
 */
struct FilmTerms
{
  double length = 0.0;   ///< arc length l_e
  double segment = 0.0;  ///< S_e (signed, for the cell on the left of 2e)
  double lengthGradient[5] = {};  ///< d(2 l_e) over the five unknowns
  double segmentGradient[5] = {}; ///< dS_e
  double hessian[15] = {};        ///< lower triangle of d2(2 l_e - w S_e - w shoelace), row-major
};
void FilmLagrangianTerms(const Mesh& mesh, Index e, double w, FilmTerms& out);

/** Index of entry (i, j), i >= j, of a lower-triangular row-major 5x5 block. */
constexpr int LowerIndex(int i, int j) { return i * (i + 1) / 2 + j; }

/**
 * The gradient of real cell f's area over positions and bulges: emit(kind, index, value) with
 * kind 0 for a junction's x (index = junction), 1 for its y, 2 for a bulge (index = film); the same
 * entries in the same order for a given topology.
 */
template <class Emit>
void CellAreaGradient(const Mesh& mesh, Index f, Emit&& emit);

// ---- Template definitions -------------------------------------------------------------------

template <class Emit>
void CellAreaGradient(const Mesh& m, Index f, Emit&& emit)
{
  const Index start = m.cells[f].halfEdge;
  Index h = start;
  do
  {
    const Index before = m.Prev(h);
    const Index v = m.Origin(h);
    // Shoelace: dA/dx_k = (y_(k+1) - y_(k-1)) / 2, dA/dy_k = (x_(k-1) - x_(k+1)) / 2.
    const Vec2 c = m.Chord(h), cb = m.Chord(before);
    emit(0, v, 0.5 * (c.y + cb.y));
    emit(1, v, -0.5 * (c.x + cb.x));
    // The segment of film h: S = g(beta) |c|^2 / 8, dS/dc = g c / 4, beta = Bulge(h).
    const double beta = m.Bulge(h);
    const ArcShape s = ArcShapeOf(beta);
    const Index w = m.Dest(h);
    const double gx = 0.25 * s.g * c.x, gy = 0.25 * s.g * c.y;
    emit(0, w, gx);
    emit(1, w, gy);
    emit(0, v, -gx);
    emit(1, v, -gy);
    const double sign = (h & 1) ? -1.0 : 1.0; // d/d(bulge of the film) = sign * d/d beta
    emit(2, Mesh::FilmOf(h), sign * s.dg * (c.x * c.x + c.y * c.y) / 8.0);
    h = m.Next(h);
  } while (h != start);
}

template <class Emit>
void AreaRowEntries(const Mesh& m, const ResidualLayout& layout, Index f, Emit&& emit)
{
  const int row = layout.AreaRow(f);
  const double scale = 1.0 / m.cells[f].targetArea;
  CellAreaGradient(m, f, [&](int kind, Index i, double value) {
    emit(row, kind == 2 ? layout.FirstBulge + i : 2 * i + kind, scale * value);
  });
}

template <class Emit>
void AngleRowEntries(const Mesh& m, const ResidualLayout& layout, Index v, Emit&& emit)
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
    const int row = layout.FirstAngle + 2 * v + k;
    for (int j = 0; j < 2; ++j)
    {
      const Index he = hk[k + j];
      const double sign = j == 0 ? 1.0 : -1.0; // + d phi_k - d phi_(k+1)
      const Vec2 c = m.Chord(he);
      const double L2 = c.x * c.x + c.y * c.y;
      const Vec2 g{ -c.y / L2, c.x / L2 }; // d(direction)/d(chord)
      const Index w = m.Dest(he);
      emit(row, 2 * w, sign * g.x);
      emit(row, 2 * w + 1, sign * g.y);
      emit(row, 2 * v, -sign * g.x);
      emit(row, 2 * v + 1, -sign * g.y);
      const double bulgeSign = (he & 1) ? -1.0 : 1.0;
      emit(row, layout.FirstBulge + Mesh::FilmOf(he), -sign * bulgeSign);
    }
  }
}

template <class Emit>
void LaplaceRowEntries(
  const Mesh& m, const ResidualLayout& layout, double gamma, Index e, Emit&& emit)
{
  const int row = layout.FirstLaplace + e;
  const Index h = 2 * e;
  const Vec2 c = m.Chord(h);
  const double L = Norm(c);
  const Index left = m.Face(h), right = m.Face(h + 1);
  const double dP = (m.cells[left].pressure - m.cells[right].pressure) / gamma;
  emit(row, layout.FirstBulge + e, std::cos(m.bulges[e]));
  if (layout.PressureColumn[left] >= 0)
  {
    emit(row, layout.PressureColumn[left], -L / 4.0);
  }
  if (layout.PressureColumn[right] >= 0)
  {
    emit(row, layout.PressureColumn[right], L / 4.0);
  }
  const Vec2 u = L > 0.0 ? (1.0 / L) * c : Vec2{ 0.0, 0.0 };
  const Index a = m.Origin(h), b = m.Dest(h);
  emit(row, 2 * b, -dP / 4.0 * u.x);
  emit(row, 2 * b + 1, -dP / 4.0 * u.y);
  emit(row, 2 * a, dP / 4.0 * u.x);
  emit(row, 2 * a + 1, dP / 4.0 * u.y);
}

} // namespace foam

#endif
