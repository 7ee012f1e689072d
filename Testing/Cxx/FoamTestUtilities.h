// Helpers shared by the tests.
#ifndef FoamTestUtilities_h
#define FoamTestUtilities_h

#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamMesh.h"
#include "FoamNewton.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace foamtest
{

/** True in a sanitizer tree (FOAMVTK_SANITIZE), where the heaviest tests run smaller. */
#ifdef FOAMVTK_SANITIZED
constexpr bool Sanitized = true;
#else
constexpr bool Sanitized = false;
#endif

/** n, or `sanitized` in a sanitizer tree. */
inline long long Scaled(long long n, long long sanitized)
{
  return Sanitized ? sanitized : n;
}

/** A random Voronoi network (GenerateNetwork; a failure is a test failure, and the mesh empty). */
inline foam::Mesh RandomNetwork(foam::Boundary boundary, long long cells, std::uint64_t seed)
{
  foam::GeneratorOptions g;
  g.boundary = boundary;
  g.cells = cells;
  g.seed = seed;
  foam::Mesh m;
  std::string err;
  EXPECT_TRUE(foam::GenerateNetwork(g, m, &err)) << err;
  return m;
}

/** Newton options (the default saddle-point method unless given) with an iteration limit and
 *  T_dist (0: no T1 flips). */
inline foam::NewtonOptions Newton(int iterations, double tDist = 0.0,
  foam::NewtonMethod method = foam::NewtonMethod::SaddlePoint)
{
  foam::NewtonOptions o = foam::NewtonOptions::For(method);
  o.maxIterations = iterations;
  o.t1.distance = tDist;
  return o;
}

/** True when some problem of the report has the rule (and the element, if given). */
inline bool HasProblem(
  const foam::ValidationReport& r, const std::string& rule, const std::string& element = "")
{
  for (const auto& p : r.problems)
  {
    if (p.rule == rule && (element.empty() || p.element == element))
    {
      return true;
    }
  }
  return false;
}

inline std::string Problems(const foam::ValidationReport& r)
{
  std::string s;
  for (const auto& p : r.problems)
  {
    s += p.ToString() + "\n";
  }
  return s;
}

/** Side-number statistics of a set of cells. */
struct SideStats
{
  std::map<int, long long> count;
  long long cells = 0;
  long long sumN = 0;
  double mean = 0.0;
  double mu2 = 0.0;
  double P(int n) const
  {
    auto it = count.find(n);
    return it == count.end() ? 0.0 : double(it->second) / double(cells);
  }
};

/** Statistics over the real cells; with interiorOnly, cells touching the ghost are left out. */
inline SideStats Sides(const foam::Mesh& m, bool interiorOnly = false)
{
  SideStats s;
  double sum2 = 0.0;
  for (foam::Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    if (interiorOnly)
    {
      bool boundary = false;
      for (foam::Index h : m.FaceHalfEdges(f))
      {
        boundary = boundary || m.IsGhost(m.Face(foam::Mesh::Twin(h)));
      }
      if (boundary)
      {
        continue;
      }
    }
    const int n = m.Sides(f);
    s.count[n]++;
    s.cells++;
    s.sumN += n;
    sum2 += double(n) * n;
  }
  s.mean = double(s.sumN) / double(s.cells);
  s.mu2 = sum2 / double(s.cells) - s.mean * s.mean;
  return s;
}

/** Largest deviation from zero of the sum of the three unit tangents over all junctions. */
inline double MaxTangentImbalance(const foam::Mesh& m)
{
  double worst = 0.0;
  for (foam::Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    foam::Vec2 sum{ 0.0, 0.0 };
    foam::Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k)
    {
      sum = sum + foam::StartTangent(m, h);
      h = m.NextAround(h);
    }
    worst = std::max(worst, std::hypot(sum.x, sum.y));
  }
  return worst;
}

/** Largest distance between the junctions of a and b after removing the best rigid motion of b
 *  onto a (translation; for free clusters also rotation). Periodic: minimal-image differences. */
inline double JunctionDistanceModuloRigidMotion(const foam::Mesh& a, const foam::Mesh& b)
{
  const foam::Index nv = a.NumberOfJunctions();
  std::vector<foam::Vec2> d(nv);
  foam::Vec2 mean;
  for (foam::Index v = 0; v < nv; ++v)
  {
    foam::Vec2 x = b.junctions[v].pos - a.junctions[v].pos;
    if (a.IsPeriodic())
    {
      x.x -= a.lx * std::round(x.x / a.lx);
      x.y -= a.ly * std::round(x.y / a.ly);
    }
    d[v] = x;
    mean = mean + (1.0 / nv) * x;
  }
  double rotation = 0.0;
  foam::Vec2 centre;
  if (!a.IsPeriodic())
  {
    for (foam::Index v = 0; v < nv; ++v)
    {
      centre = centre + (1.0 / nv) * a.junctions[v].pos;
    }
    double c = 0.0, s = 0.0;
    for (foam::Index v = 0; v < nv; ++v)
    {
      const foam::Vec2 p = a.junctions[v].pos - centre;
      const foam::Vec2 q = p + d[v] - mean;
      c += Dot(p, q);
      s += Cross(p, q);
    }
    rotation = std::atan2(s, c);
  }
  double worst = 0.0;
  for (foam::Index v = 0; v < nv; ++v)
  {
    // b = R (a - centre) + centre + mean: what is left after that rigid motion.
    const foam::Vec2 p = a.junctions[v].pos - centre;
    const foam::Vec2 rp = { std::cos(rotation) * p.x - std::sin(rotation) * p.y,
      std::sin(rotation) * p.x + std::cos(rotation) * p.y };
    const foam::Vec2 rest = p + d[v] - mean - rp;
    worst = std::max(worst, std::hypot(rest.x, rest.y));
  }
  return worst;
}

} // namespace foamtest

#endif
