#include "FoamEquations.h"

#include "FoamGeometry.h"

#include <cmath>

namespace foam
{

namespace
{
// Taylor coefficients (from exact rationals): f(x) = x / sin x = sum F[k] x^(2k) and
// g(x) = (2x - sin 2x) / sin^2 x = sum G[k] x^(2k+1). At |x| = 0.75 the first term left out is
// below 1e-19 of the sum.
constexpr int SeriesTerms = 17;
constexpr double F[SeriesTerms] = { 1, 0.16666666666666666, 0.019444444444444445,
  0.0020502645502645501, 0.0002099867724867725, 2.1336045641601196e-05, 2.1633474427786596e-06,
  2.192327134456764e-07, 2.2213930853920414e-08, 2.2507674795567867e-09, 2.2805107707218211e-10,
  2.3106421580996967e-11, 2.3411704028931947e-12, 2.3721016693292245e-13, 2.4034415154237358e-14,
  2.4351953983824319e-15, 2.4673688033682493e-16 };
constexpr double G[SeriesTerms] = { 1.3333333333333333, 0.17777777777777778,
  0.025396825396825397, 0.0033862433862433864, 0.00042755598311153866, 5.194570273935353e-05,
  6.139265398524658e-06, 7.108674812793497e-07, 8.102824746051237e-08, 9.1220604818368723e-09,
  1.0166830343561154e-09, 1.1237619273515945e-10, 1.23349290481215e-11, 1.3459272586652316e-12,
  1.4611172417510022e-13, 1.5791160348910128e-14, 1.6999777484430151e-15 };
constexpr double SeriesLimit = 0.75;
} // namespace

ArcShape ArcShapeOf(double x)
{
  ArcShape a;
  if (std::abs(x) < SeriesLimit)
  {
    // Horner in x^2, from the highest term; the sums of odd powers carry one x outside.
    const double x2 = x * x;
    double f = 0, df = 0, d2f = 0, g = 0, dg = 0, d2g = 0;
    for (int k = SeriesTerms - 1; k >= 0; --k)
    {
      f = f * x2 + F[k];                     // sum F_k x^(2k)
      g = g * x2 + G[k];                     // sum G_k x^(2k+1) / x
      dg = dg * x2 + (2.0 * k + 1.0) * G[k]; // sum (2k+1) G_k x^(2k)
      if (k >= 1)
      {
        df = df * x2 + 2.0 * k * F[k];                       // sum 2k F_k x^(2k-1) / x
        d2f = d2f * x2 + 2.0 * k * (2.0 * k - 1.0) * F[k];   // sum 2k (2k-1) F_k x^(2k-2)
        d2g = d2g * x2 + (2.0 * k + 1.0) * (2.0 * k) * G[k]; // sum (2k+1) 2k G_k x^(2k-1) / x
      }
    }
    a.f = f;
    a.df = x * df;
    a.d2f = d2f;
    a.g = x * g;
    a.dg = dg;
    a.d2g = x * d2g;
    return a;
  }
  const double s = std::sin(x), c = std::cos(x);
  const double q = 2.0 * x - std::sin(2.0 * x);
  a.f = x / s;
  a.df = (s - x * c) / (s * s);
  a.d2f = (x * (1.0 + c * c) - 2.0 * s * c) / (s * s * s);
  a.g = q / (s * s);
  a.dg = 4.0 - 2.0 * c * q / (s * s * s);
  a.d2g = 2.0 * q / (s * s) - 8.0 * c / s + 6.0 * c * c * q / (s * s * s * s);
  return a;
}

double AreaResidual(const Mesh& m, Index f)
{
  const double t = m.cells[f].targetArea;
  return (CellArea(m, f) - t) / t;
}

void JunctionAngles(const Mesh& m, Index v, double angles[3])
{
  Index h = m.junctions[v].halfEdge;
  Vec2 t[3];
  for (int k = 0; k < 3; ++k)
  {
    t[k] = StartTangent(m, h);
    h = m.NextAround(h);
  }
  for (int k = 0; k < 3; ++k)
  {
    // Clockwise angle from t[k] to t[k+1], in [0, 2 pi).
    const Vec2 a = t[k], b = t[(k + 1) % 3];
    double x = std::atan2(Cross(b, a), Dot(a, b));
    if (x < 0.0)
    {
      x += 2.0 * Pi;
    }
    angles[k] = x;
  }
}

double LaplaceResidual(const Mesh& m, Index h, double gamma)
{
  const Vec2 c = m.Chord(h);
  const double L = Norm(c);
  const double dp = m.cells[m.Face(h)].pressure - m.cells[m.Face(Mesh::Twin(h))].pressure;
  return std::sin(m.Bulge(h)) - L * dp / (4.0 * gamma);
}

ResidualLayout::ResidualLayout(const Mesh& m)
{
  this->PressureColumn.assign(m.NumberOfFaces(), -1);
  this->FirstPressure = 2 * m.NumberOfJunctions();
  int k = this->FirstPressure;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      this->PressureColumn[f] = k++;
      this->AreaCell.push_back(f);
    }
  }
  this->FirstBulge = k;
  this->Size = k + m.NumberOfFilms();
  this->FirstAngle = m.NumberOfCells();
  this->FirstLaplace = this->FirstAngle + 2 * m.NumberOfJunctions();
}

double ResidualRow(const Mesh& m, const ResidualLayout& layout, double gamma, int r)
{
  if (r < layout.FirstAngle)
  {
    return AreaResidual(m, layout.AreaCell[r]);
  }
  if (r < layout.FirstLaplace)
  {
    double a[3];
    JunctionAngles(m, (r - layout.FirstAngle) / 2, a);
    return a[(r - layout.FirstAngle) % 2] - TwoPiOverThree;
  }
  return LaplaceResidual(m, 2 * (r - layout.FirstLaplace), gamma);
}

void FilmLagrangianTerms(const Mesh& m, Index e, double w, FilmTerms& out)
{
  const Vec2 c = m.Chord(2 * e);
  const double L2 = c.x * c.x + c.y * c.y;
  const double L = std::sqrt(L2);
  const ArcShape s = ArcShapeOf(m.bulges[e]);
  const Vec2 u = L > 0.0 ? (1.0 / L) * c : Vec2{ 0.0, 0.0 };
  out.length = L * s.f;
  out.segment = s.g * L2 / 8.0;
  // d(2 l)/dc = 2 f u, d(2 l)/dtheta = 2 L f'; dS/dc = g c / 4, dS/dtheta = g' L^2 / 8.
  const double lc[2] = { 2.0 * s.f * u.x, 2.0 * s.f * u.y };
  const double sc[2] = { 0.25 * s.g * c.x, 0.25 * s.g * c.y };
  out.lengthGradient[0] = -lc[0];
  out.lengthGradient[1] = -lc[1];
  out.lengthGradient[2] = lc[0];
  out.lengthGradient[3] = lc[1];
  out.lengthGradient[4] = 2.0 * L * s.df;
  out.segmentGradient[0] = -sc[0];
  out.segmentGradient[1] = -sc[1];
  out.segmentGradient[2] = sc[0];
  out.segmentGradient[3] = sc[1];
  out.segmentGradient[4] = s.dg * L2 / 8.0;
  // Q = 2 l - w S over the chord c and theta:
  //   Qcc = 2 (f / L) (I - u u^T) - w (g / 4) I, Qct = 2 f' u - w (g' / 4) c,
  //   Qtt = 2 L f'' - w g'' L^2 / 8;
  // the chord is x_b - x_a (+ the offset): blocks aa = bb = Qcc, ab = -Qcc, a theta = -Qct,
  // b theta = +Qct.
  const double stiff = L > 1e-300 ? 2.0 * s.f / L : 0.0;
  const double qcc[3] = { stiff * (1.0 - u.x * u.x) - 0.25 * w * s.g, -stiff * u.x * u.y,
    stiff * (1.0 - u.y * u.y) - 0.25 * w * s.g }; // xx, xy, yy
  const double qct[2] = { 2.0 * s.df * u.x - 0.25 * w * s.dg * c.x,
    2.0 * s.df * u.y - 0.25 * w * s.dg * c.y };
  const double qtt = 2.0 * L * s.d2f - w * s.d2g * L2 / 8.0;
  double* H = out.hessian;
  H[LowerIndex(0, 0)] = qcc[0];
  H[LowerIndex(1, 0)] = qcc[1];
  H[LowerIndex(1, 1)] = qcc[2];
  H[LowerIndex(2, 0)] = -qcc[0];
  H[LowerIndex(2, 1)] = -qcc[1];
  H[LowerIndex(2, 2)] = qcc[0];
  H[LowerIndex(3, 0)] = -qcc[1];
  H[LowerIndex(3, 1)] = -qcc[2];
  H[LowerIndex(3, 2)] = qcc[1];
  H[LowerIndex(3, 3)] = qcc[2];
  H[LowerIndex(4, 0)] = -qct[0];
  H[LowerIndex(4, 1)] = -qct[1];
  H[LowerIndex(4, 2)] = qct[0];
  H[LowerIndex(4, 3)] = qct[1];
  H[LowerIndex(4, 4)] = qtt;
  // The shoelace terms of the chord in both cells: -w/2 at (y_b, x_a), +w/2 at (x_b, y_a).
  H[LowerIndex(3, 0)] -= 0.5 * w;
  H[LowerIndex(2, 1)] += 0.5 * w;
}

} // namespace foam
