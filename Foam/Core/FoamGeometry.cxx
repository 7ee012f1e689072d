#include "FoamGeometry.h"

#include <cmath>

namespace foam
{

namespace
{
/** 2x - sin(2x), by its series for small |x| (no cancellation), directly otherwise. */
double TwoXMinusSin2X(double x)
{
  if (std::abs(x) > 0.25)
  {
    return 2.0 * x - std::sin(2.0 * x);
  }
  // sum_{k>=1} (-1)^(k+1) (2x)^(2k+1) / (2k+1)!
  const double y = 2.0 * x;
  const double y2 = y * y;
  double term = y * y2 / 6.0;
  double sum = term;
  for (int k = 2; k < 12; ++k)
  {
    term *= -y2 / ((2.0 * k) * (2.0 * k + 1.0));
    sum += term;
    if (std::abs(term) < 1e-18 * std::abs(sum))
    {
      break;
    }
  }
  return sum;
}
}

double SegmentAreaDerivative(double theta, double chordLength)
{
  const double L2 = chordLength * chordLength;
  if (std::abs(theta) < 1e-3)
  {
    // d/dtheta of L^2 (theta/6 + theta^3/45 + theta^5/315 + ...): error below 1e-17 here.
    const double t2 = theta * theta;
    return L2 * (1.0 / 6.0 + t2 / 15.0 + t2 * t2 / 63.0);
  }
  // S = L^2 g / 8 with g = (2 theta - sin 2 theta) / sin^2 theta;
  // g' = 4 - 2 cos(theta) (2 theta - sin 2 theta) / sin^3 theta.
  const double s = std::sin(theta);
  return L2 * (4.0 - 2.0 * std::cos(theta) * TwoXMinusSin2X(theta) / (s * s * s)) / 8.0;
}

double SegmentArea(double theta, double chordLength)
{
  if (theta == 0.0 || chordLength == 0.0)
  {
    return 0.0;
  }
  const double L2 = chordLength * chordLength;
  if (std::abs(theta) < 1e-4)
  {
    // L^2 (theta/6 + theta^3/45 + ...): no underflow of the ratio for tiny theta.
    return L2 * theta * (1.0 / 6.0 + theta * theta / 45.0);
  }
  const double s = std::sin(theta);
  return L2 * TwoXMinusSin2X(theta) / (8.0 * s * s);
}

double BulgeForSegmentArea(double area, double chordLength)
{
  if (area == 0.0 || !(chordLength > 0.0))
  {
    return 0.0;
  }
  const double target = std::abs(area);
  // g(theta) = SegmentArea(theta, L) is increasing on (0, pi), from 0 to infinity.
  double lo = 0.0;
  double hi = Pi;
  double theta = std::min(6.0 * target / (chordLength * chordLength), Pi / 2); // small-angle guess
  for (int it = 0; it < 200; ++it)
  {
    const double g = SegmentArea(theta, chordLength) - target;
    if (g == 0.0)
    {
      break;
    }
    if (g < 0.0)
    {
      lo = theta;
    }
    else
    {
      hi = theta;
    }
    // Newton step with dg/dtheta = L^2 (sin t - t cos t) / (2 sin^3 t) ... safeguarded by bisection.
    const double s = std::sin(theta);
    const double d = chordLength * chordLength * (s - theta * std::cos(theta)) / (2.0 * s * s * s);
    double next = theta - g / d;
    if (!(next > lo && next < hi) || !std::isfinite(next))
    {
      next = 0.5 * (lo + hi);
    }
    if (std::abs(next - theta) <= 1e-16 * theta)
    {
      theta = next;
      break;
    }
    theta = next;
  }
  return area > 0.0 ? theta : -theta;
}

double ArcLength(double theta, double chordLength)
{
  if (theta == 0.0)
  {
    return chordLength;
  }
  return chordLength * theta / std::sin(theta);
}

Vec2 ArcPoint(Vec2 a, Vec2 b, double theta, double t)
{
  const Vec2 c = b - a;
  if (theta == 0.0)
  {
    return a + t * c;
  }
  // Start tangent: the chord turned clockwise by theta; the arc then turns counter-clockwise by
  // phi = 2 theta t about a centre on its left (for theta > 0; both signs flip for theta < 0).
  const double L = Norm(c);
  const Vec2 u = (1.0 / L) * c;
  const double ct = std::cos(theta), st = std::sin(theta);
  const Vec2 et{ u.x * ct + u.y * st, -u.x * st + u.y * ct }; // rotate by -theta
  const Vec2 er{ -et.y, et.x };                               // et rotated by +90 degrees
  const double phi = 2.0 * theta * t;
  const double half = std::sin(0.5 * phi);
  // r sin(phi) and r (1 - cos phi) with r = L / (2 sin theta), written without cancellation.
  const double along = L * std::sin(phi) / (2.0 * st);
  const double side = L * half * half / st;
  return a + along * et + side * er;
}


namespace
{
/** The chord of h turned by sign * theta: the arc's direction at its start (-1) or end (+1). */
Vec2 TurnedChord(const Mesh& m, Index h, double sign)
{
  const Vec2 c = m.Chord(h);
  const double L = Norm(c);
  const Vec2 u = (1.0 / L) * c;
  const double a = sign * m.Bulge(h);
  const double ca = std::cos(a), sa = std::sin(a);
  return { u.x * ca - u.y * sa, u.x * sa + u.y * ca };
}
}

Vec2 StartTangent(const Mesh& m, Index h)
{
  return TurnedChord(m, h, -1.0);
}

Vec2 EndTangent(const Mesh& m, Index h)
{
  return TurnedChord(m, h, 1.0);
}

double CellTurning(const Mesh& m, Index f)
{
  // Along film h the tangent turns by 2 Bulge(h); at the junction after it, from h's end
  // tangent (its chord's direction plus its bulge) to the next film's start tangent (that
  // chord's direction minus its bulge), by an angle in [-pi, pi). One atan2 per film, for its
  // chord's direction (turning both tangents of every junction instead was 10% of a raw
  // 10,000-cell relax, in the step's test for broken cells).
  const Index start = m.cells[f].halfEdge;
  const auto direction = [&m](Index h)
  {
    const Vec2 c = m.Chord(h);
    return std::atan2(c.y, c.x);
  };
  const double first = direction(start);
  double here = first;
  double turning = 0.0;
  Index h = start;
  do
  {
    const Index n = m.Next(h);
    const double next = n == start ? first : direction(n);
    double corner = (next - m.Bulge(n)) - (here + m.Bulge(h));
    corner -= 2.0 * Pi * std::floor((corner + Pi) / (2.0 * Pi)); // into [-pi, pi) (NaN stays)
    turning += 2.0 * m.Bulge(h) + corner;
    here = next;
    h = n;
  } while (h != start);
  return turning;
}

double PolygonArea(const std::vector<Vec2>& p)
{
  double s = 0.0;
  const std::size_t n = p.size();
  if (n < 3)
  {
    return 0.0;
  }
  // Relative to the first point, for precision far from the origin.
  for (std::size_t i = 1; i + 1 < n; ++i)
  {
    s += Cross(p[i] - p[0], p[i + 1] - p[0]);
  }
  return 0.5 * s;
}

std::vector<Vec2> FacePolygon(const Mesh& m, Index f)
{
  std::vector<Vec2> out;
  const Index start = m.cells[f].halfEdge;
  Vec2 p = m.junctions[m.Origin(start)].pos;
  Index h = start;
  do
  {
    out.push_back(p);
    p = p + m.Chord(h);
    h = m.Next(h);
  } while (h != start);
  return out;
}

double CellArea(const Mesh& m, Index f)
{
  // Shoelace over the unwrapped junctions, relative to the first, plus the segments.
  const Index start = m.cells[f].halfEdge;
  Vec2 p{ 0.0, 0.0 };
  double twice = 0.0, segments = 0.0;
  Index h = start;
  do
  {
    const Vec2 c = m.Chord(h);
    const Vec2 q = p + c;
    twice += Cross(p, q);
    const double theta = m.Bulge(h);
    if (theta != 0.0)
    {
      segments += SegmentArea(theta, Norm(c));
    }
    p = q;
    h = m.Next(h);
  } while (h != start);
  return 0.5 * twice + segments;
}

double CellPerimeter(const Mesh& m, Index f)
{
  double len = 0.0;
  const Index start = m.cells[f].halfEdge;
  Index h = start;
  do
  {
    const Vec2 c = m.Chord(h);
    len += ArcLength(m.Bulge(h), Norm(c));
    h = m.Next(h);
  } while (h != start);
  return len;
}

Index SetTargetAreasToAreas(Mesh& m)
{
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const double a = CellArea(m, f);
    if (!(a > 0.0))
    {
      return f;
    }
    m.cells[f].targetArea = a;
  }
  return None;
}

double TotalCellArea(const Mesh& m)
{
  double sum = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      sum += CellArea(m, f);
    }
  }
  return sum;
}

void BalancePeriodicTargets(Mesh& m)
{
  if (!m.IsPeriodic())
  {
    return;
  }
  for (int pass = 0; pass < 2; ++pass)
  {
    // Neumaier's compensated sum.
    double sum = 0.0, compensation = 0.0;
    for (const Cell& c : m.cells)
    {
      const double t = sum + c.targetArea;
      compensation += std::abs(sum) >= std::abs(c.targetArea) ? (sum - t) + c.targetArea
                                                              : (c.targetArea - t) + sum;
      sum = t;
    }
    const double total = sum + compensation;
    const double residual = std::fma(m.lx, m.ly, -total);
    if (residual == 0.0 || !(total > 0.0))
    {
      return;
    }
    const double share = residual / total;
    for (Cell& c : m.cells)
    {
      c.targetArea += share * c.targetArea;
    }
  }
}

} // namespace foam
