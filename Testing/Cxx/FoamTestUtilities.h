// Helpers shared by the tests.
#ifndef FoamTestUtilities_h
#define FoamTestUtilities_h

#include "FoamGeometry.h"
#include "FoamMesh.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

namespace foamtest
{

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

} // namespace foamtest

#endif
