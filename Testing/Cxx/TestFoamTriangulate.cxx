#include "FoamGeometry.h"
#include "FoamRandom.h"
#include "FoamTriangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

using namespace foam;

namespace
{
constexpr double TwoPi = 6.283185307179586;

double TriangleArea(const std::vector<Vec2>& p, int a, int b, int c)
{
  return 0.5 * Cross(p[b] - p[a], p[c] - p[a]);
}

/**
 * The triangles cover the polygon exactly: n - 2 of them, each counter-clockwise and of positive
 * area, their areas adding up to the polygon's, every polygon edge in one triangle and every
 * other edge in two (so they neither overlap nor leave a gap).
 */
void ExpectExactCover(const std::vector<Vec2>& p, const std::vector<std::array<int, 3>>& t)
{
  const int n = static_cast<int>(p.size());
  ASSERT_EQ(static_cast<int>(t.size()), n - 2);
  double sum = 0.0, scale = 0.0;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& tri : t)
  {
    const double a = TriangleArea(p, tri[0], tri[1], tri[2]);
    EXPECT_GE(a, 0.0);
    sum += a;
    scale += std::abs(a);
    for (int r = 0; r < 3; ++r)
    {
      ++directed[{ tri[r], tri[(r + 1) % 3] }];
    }
  }
  EXPECT_NEAR(sum, PolygonArea(p), 1e-12 * scale);
  for (const auto& [edge, count] : directed)
  {
    EXPECT_EQ(count, 1);
    const bool boundary = (edge.second - edge.first + n) % n == 1;
    // A boundary edge runs forward once; any other edge is there in both directions.
    EXPECT_EQ(directed.count({ edge.second, edge.first }), boundary ? 0u : 1u)
      << edge.first << "-" << edge.second;
  }
  for (int k = 0; k < n; ++k)
  {
    EXPECT_EQ(directed.count({ k, (k + 1) % n }), 1u) << "polygon edge " << k;
  }
}

/** The strip's non-degenerate triangles in VTK's convention: exactly `t`, each once. */
void ExpectStripHolds(const std::vector<int>& s, std::vector<std::array<int, 3>> t)
{
  auto canonical = [](std::array<int, 3> a) {
    const int r = static_cast<int>(std::min_element(a.begin(), a.end()) - a.begin());
    return std::array<int, 3>{ a[r], a[(r + 1) % 3], a[(r + 2) % 3] }; // same orientation
  };
  std::multiset<std::array<int, 3>> want, got;
  for (const auto& tri : t)
  {
    want.insert(canonical(tri));
  }
  for (std::size_t i = 0; i + 2 < s.size(); ++i)
  {
    std::array<int, 3> tri{ s[i], s[i + 1], s[i + 2] };
    if (i % 2 == 1)
    {
      std::swap(tri[0], tri[1]);
    }
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2])
    {
      got.insert(canonical(tri));
    }
  }
  EXPECT_EQ(got, want);
}

/** A random simple polygon star-shaped about the origin: n corners at increasing angles. */
std::vector<Vec2> Star(Random& random, int n, double wobble)
{
  std::vector<double> angle(n);
  for (int k = 0; k < n; ++k)
  {
    angle[k] = TwoPi * (k + 0.8 * random.Uniform()) / n;
  }
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k)
  {
    const double r = 1.0 + wobble * (random.Uniform() - 0.5);
    p.push_back({ r * std::cos(angle[k]), r * std::sin(angle[k]) });
  }
  return p;
}
} // namespace

TEST(FoamTriangulate, ConvexPolygonsZigZag)
{
  Random random(3);
  for (int n = 3; n < 40; ++n)
  {
    std::vector<Vec2> p;
    for (int k = 0; k < n; ++k)
    {
      p.push_back({ std::cos(TwoPi * k / n), std::sin(TwoPi * k / n) });
    }
    std::vector<std::array<int, 3>> t;
    ASSERT_TRUE(TriangulatePolygon(p, t)) << n;
    ExpectExactCover(p, t);
    const std::vector<int> s = TriangleStrip(t);
    ExpectStripHolds(s, t);
    // A zig-zag needs no degenerate join: one point per triangle after the first two.
    EXPECT_EQ(s.size(), static_cast<std::size_t>(n)) << n;
  }
}

TEST(FoamTriangulate, NonConvexPolygonsAreCoveredExactly)
{
  Random random(11);
  int nonConvex = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    const int n = 4 + static_cast<int>(random.Uniform() * 60);
    const std::vector<Vec2> p = Star(random, n, 1.6);
    std::vector<std::array<int, 3>> t;
    ASSERT_TRUE(TriangulatePolygon(p, t)) << trial;
    ExpectExactCover(p, t);
    ExpectStripHolds(TriangleStrip(t), t);
    // Star-shaped about the origin, but mostly from none of their corners: a fan from corner 0
    // (what VTK does with a polygon) covers more than the polygon.
    double fan = 0.0;
    for (int k = 1; k + 1 < n; ++k)
    {
      fan += std::abs(TriangleArea(p, 0, k, k + 1));
    }
    nonConvex += fan > PolygonArea(p) * (1.0 + 1e-9);
  }
  EXPECT_GT(nonConvex, 200);
}

TEST(FoamTriangulate, CombsAndSpiralsThatNoPointSeesWhole)
{
  // A comb: teeth along the bottom; no point sees into every tooth.
  std::vector<Vec2> comb{ { 0, 0 } };
  for (int k = 0; k < 20; ++k)
  {
    comb.push_back({ k + 0.2, 0.0 });
    comb.push_back({ k + 0.2, -3.0 });
    comb.push_back({ k + 0.8, -3.0 });
    comb.push_back({ k + 0.8, 0.0 });
  }
  comb.push_back({ 21, 0 });
  comb.push_back({ 21, 1 });
  comb.push_back({ 0, 1 });
  // Collinear points along the top and bottom, too.
  std::vector<std::array<int, 3>> t;
  ASSERT_TRUE(TriangulatePolygon(comb, t));
  ExpectExactCover(comb, t);
  ExpectStripHolds(TriangleStrip(t), t);
  // A spiral band, sampled finely (the shape of a long curved film's neighbourhood).
  std::vector<Vec2> spiral;
  const int m = 400;
  for (int k = 0; k <= m; ++k)
  {
    const double a = 3.0 * TwoPi * k / m, r = 1.0 + 0.3 * a;
    spiral.push_back({ r * std::cos(a), r * std::sin(a) });
  }
  for (int k = m; k >= 0; --k)
  {
    const double a = 3.0 * TwoPi * k / m, r = 1.3 + 0.3 * a;
    spiral.push_back({ r * std::cos(a), r * std::sin(a) });
  }
  std::reverse(spiral.begin(), spiral.end()); // counter-clockwise
  ASSERT_GT(PolygonArea(spiral), 0.0);
  ASSERT_TRUE(TriangulatePolygon(spiral, t));
  ExpectExactCover(spiral, t);
  ExpectStripHolds(TriangleStrip(t), t);
}

TEST(FoamTriangulate, NonSimplePolygonsAreRefused)
{
  std::vector<std::array<int, 3>> t;
  // A bow tie: two edges cross.
  const std::vector<Vec2> bowTie{ { 0, 0 }, { 1, 1 }, { 1, 0 }, { 0, 1 }, { -0.5, 0.5 } };
  EXPECT_FALSE(TriangulatePolygon(bowTie, t));
  EXPECT_EQ(t.size(), 3u); // the fan from point 0, as VTK would draw it
  // A point twice.
  const std::vector<Vec2> twice{ { 0, 0 }, { 2, 0 }, { 1, 0.1 }, { 2, 2 }, { 1, 0.1 }, { 0, 2 } };
  EXPECT_FALSE(TriangulatePolygon(twice, t));
  EXPECT_FALSE(TriangulatePolygon({ { 0, 0 }, { 1, 0 } }, t));
  EXPECT_TRUE(t.empty());
}
