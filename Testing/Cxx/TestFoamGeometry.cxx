// Arc geometry against closed forms: segments, lengths, points, and their inverse.
#include "FoamGeometry.h"
#include "FoamMesh.h"
#include "FoamTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace foam;

TEST(FoamGeometry, SegmentAreaClosedForms)
{
  const double L = 1.7;
  // Semicircle: half a disk of radius L/2.
  EXPECT_NEAR(SegmentArea(Pi / 2, L), Pi * L * L / 8.0, 1e-15);
  // The double bubble's outer film: radius r, chord r*sqrt(3), turning 240 degrees.
  const double r = 0.9;
  EXPECT_NEAR(SegmentArea(2 * Pi / 3, r * std::sqrt(3.0)),
    r * r * (2 * Pi / 3 + std::sqrt(3.0) / 4), 1e-14);
  // Odd in theta, zero when straight, scales as L^2.
  EXPECT_EQ(SegmentArea(0.0, L), 0.0);
  EXPECT_DOUBLE_EQ(SegmentArea(-0.7, L), -SegmentArea(0.7, L));
  EXPECT_NEAR(SegmentArea(0.7, 2 * L), 4 * SegmentArea(0.7, L), 1e-14);
}

TEST(FoamGeometry, SegmentAreaHasNoCancellationAtSmallBulge)
{
  // Leading terms: S = L^2 (theta/6 + theta^3/45 + ...) for small theta.
  const double L = 1.0;
  for (double t : { 1e-12, 1e-8, 1e-5, 1e-3 })
  {
    const double series = L * L * (t / 6.0 + t * t * t / 45.0);
    EXPECT_NEAR(SegmentArea(t, L) / series, 1.0, std::max(1e-15, t * t * t * t)) << t;
  }
  // No underflow to 0/0 for tiny bulges.
  EXPECT_DOUBLE_EQ(SegmentArea(1e-200, 1.0), 1e-200 / 6.0);
  EXPECT_DOUBLE_EQ(SegmentArea(-1e-300, 2.0), -4e-300 / 6.0);
  // The series and the direct formula meet smoothly at the switch (|theta| = 0.25).
  const double below = SegmentArea(0.25 - 1e-12, L), above = SegmentArea(0.25 + 1e-12, L);
  EXPECT_NEAR(above - below, 2e-12 * (1.0 / 6.0 + 0.0625 / 15.0), 2e-15);
}

TEST(FoamGeometry, BulgeForSegmentAreaInvertsSegmentArea)
{
  for (double t = -3.1; t <= 3.1; t += 0.05)
  {
    const double L = 0.3 + std::abs(t);
    const double s = SegmentArea(t, L);
    EXPECT_NEAR(BulgeForSegmentArea(s, L), t, 1e-12 * std::max(1.0, std::abs(t))) << t;
  }
  EXPECT_NEAR(BulgeForSegmentArea(1e-14, 1.0), 6e-14, 1e-25);
  EXPECT_EQ(BulgeForSegmentArea(0.0, 1.0), 0.0);
}

TEST(FoamGeometry, ArcLength)
{
  EXPECT_DOUBLE_EQ(ArcLength(0.0, 2.0), 2.0);
  EXPECT_NEAR(ArcLength(Pi / 2, 2.0), Pi, 1e-15);     // semicircle of radius 1
  EXPECT_NEAR(ArcLength(-Pi / 2, 2.0), Pi, 1e-15);
  const double r = 1.3;
  EXPECT_NEAR(ArcLength(2 * Pi / 3, r * std::sqrt(3.0)), 4 * Pi / 3 * r, 1e-14); // 240 degrees
  EXPECT_NEAR(ArcLength(1e-9, 1.0), 1.0, 1e-16);
}

TEST(FoamGeometry, ArcPointsLieOnTheCircle)
{
  const Vec2 a{ 0.3, -0.2 }, b{ 1.4, 0.9 };
  const Vec2 c = b - a;
  const double L = std::hypot(c.x, c.y);
  for (double theta : { 0.4, Pi / 2, 2.0, 2 * Pi / 3, -0.4, -2.5 })
  {
    const double r = L / (2 * std::sin(std::abs(theta)));
    // The centre lies on the chord's bisector, on the side away from the bulge when it is a
    // minor arc; bulge > 0 puts the arc on the right of a->b.
    const Vec2 mid = 0.5 * (a + b);
    const Vec2 left{ -c.y / L, c.x / L };
    const double offset = (L / 2) / std::tan(theta); // signed distance of the centre to the left
    const Vec2 centre = mid + offset * left;
    EXPECT_NEAR(std::hypot(ArcPoint(a, b, theta, 0.0).x - a.x, ArcPoint(a, b, theta, 0.0).y - a.y),
      0.0, 1e-15);
    const Vec2 end = ArcPoint(a, b, theta, 1.0);
    EXPECT_NEAR(end.x, b.x, 1e-14);
    EXPECT_NEAR(end.y, b.y, 1e-14);
    for (double t = 0.0; t <= 1.0; t += 0.125)
    {
      const Vec2 p = ArcPoint(a, b, theta, t);
      EXPECT_NEAR(std::hypot(p.x - centre.x, p.y - centre.y), r, 1e-13) << theta << " " << t;
    }
    // The middle of the arc is on the right of the chord for theta > 0.
    const Vec2 m = ArcPoint(a, b, theta, 0.5);
    const double side = Cross(c, m - a);
    EXPECT_EQ(side < 0, theta > 0) << theta;
    // Its distance from the chord is the sagitta (L/2) tan(theta/2).
    EXPECT_NEAR(std::abs(side) / L, (L / 2) * std::tan(std::abs(theta) / 2), 1e-13);
  }
}

TEST(FoamGeometry, PolygonArea)
{
  EXPECT_DOUBLE_EQ(PolygonArea({ { 0, 0 }, { 2, 0 }, { 2, 1 }, { 0, 1 } }), 2.0);
  EXPECT_DOUBLE_EQ(PolygonArea({ { 0, 0 }, { 0, 1 }, { 2, 1 }, { 2, 0 } }), -2.0);
  // Far from the origin the result keeps its digits.
  EXPECT_DOUBLE_EQ(
    PolygonArea({ { 1e8, 1e8 }, { 1e8 + 1, 1e8 }, { 1e8 + 1, 1e8 + 1 }, { 1e8, 1e8 + 1 } }), 1.0);
}

#include "FoamGenerators.h"

TEST(FoamGeometry, CellBoundariesTurnOnce)
{
  std::string err;
  Mesh d, f, h;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.00025, d, &err)) << err;
  ASSERT_TRUE(MakeFlower(7, 1.0, f, &err)) << err;
  ASSERT_TRUE(MakePeriodicHoneycomb(4, 4, h, &err)) << err;
  for (const Mesh* m : { &d, &f, &h })
  {
    for (Index c = 0; c < m->NumberOfFaces(); ++c)
    {
      // Real cells turn once counter-clockwise; the ghost, seen from outside, once clockwise.
      EXPECT_NEAR(CellTurning(*m, c), m->IsGhost(c) ? -2 * Pi : 2 * Pi, 1e-12) << c;
    }
  }
  // A double bubble cell: 240 + 0 degrees of arc turning plus two 60-degree corners.
  EXPECT_NEAR(CellTurning(d, 0), 2 * Pi, 1e-12);
  // Reversing a bulge past the chord folds the cell: its boundary no longer turns once.
  Mesh folded = d;
  folded.bulges[0] = -folded.bulges[0];
  EXPECT_GT(std::abs(CellTurning(folded, 1) - 2 * Pi), Pi);
}

#include <random>

TEST(FoamGeometry, CellTurningIsTheSumOfTheTangentsTurns)
{
  // CellTurning adds the chords' directions and bulges; the reference turns the tangents at
  // every junction (StartTangent, EndTangent) and measures each corner with atan2. On tangled
  // networks (random bulges up to nearly pi, junctions moved by up to a film's length) both give
  // the same rotation, corner by corner in [-pi, pi], so the same multiple of 2 pi.
  for (Boundary b : { Boundary::Free, Boundary::Periodic })
  {
    Mesh m = foamtest::RandomNetwork(b, 200, 3);
    ASSERT_GT(m.NumberOfCells(), 0);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double& theta : m.bulges)
    {
      theta = 3.1 * u(rng);
    }
    for (Junction& j : m.junctions)
    {
      j.pos.x += 0.8 * u(rng);
      j.pos.y += 0.8 * u(rng);
    }
    int simple = 0, other = 0;
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      double reference = 0.0;
      const Index start = m.cells[f].halfEdge;
      Index h = start;
      do
      {
        const Index n = m.Next(h);
        const Vec2 in = EndTangent(m, h), out = StartTangent(m, n);
        reference += 2.0 * m.Bulge(h) + std::atan2(Cross(in, out), Dot(in, out));
        h = n;
      } while (h != start);
      EXPECT_NEAR(CellTurning(m, f), reference, 1e-9) << BoundaryName(b) << " cell " << f;
      (std::abs(reference - 2 * Pi) < Pi ? simple : other)++;
    }
    EXPECT_GT(other, 10) << "the case should tangle many cells";
    EXPECT_GT(simple, 10);
  }
}
