/**
 * @file FoamGeometry.h
 * @brief Circular-arc film geometry: segments, arc points and lengths, cell areas.
 *
 * A film is an arc over a chord of length L with bulge theta in (-pi, pi) (see FoamMesh.h): the
 * arc turns by 2*theta, its radius is L / (2 sin|theta|), and the circular segment between chord
 * and arc has the signed area L^2 (2 theta - sin 2 theta) / (8 sin^2 theta), positive when the arc
 * lies to the right of the chord. Every formula here is evaluated without cancellation as theta
 * goes to zero and passes smoothly through the semicircle (theta = pi/2).
 */
#ifndef FoamGeometry_h
#define FoamGeometry_h

#include "FoamMesh.h"

#include <vector>

namespace foam
{

constexpr double Pi = 3.14159265358979323846;

/** Signed area between the chord (length L) and the arc of bulge theta. */
double SegmentArea(double theta, double chordLength);

/** The bulge theta in (-pi, pi) whose segment over a chord of length L has signed area S. */
double BulgeForSegmentArea(double area, double chordLength);

/** Arc length of a film of bulge theta over a chord of length L (L when theta = 0). */
double ArcLength(double theta, double chordLength);

/** d SegmentArea / d theta at fixed chord (no cancellation as theta goes to zero). */
double SegmentAreaDerivative(double theta, double chordLength);

/** Point at arc-length fraction t in [0,1] on the arc from a to b with bulge theta. */
Vec2 ArcPoint(Vec2 a, Vec2 b, double theta, double t);

/** Unit tangent of the arc of half-edge h where it leaves its origin (the chord turned by -theta). */
Vec2 StartTangent(const Mesh& mesh, Index h);

/** Unit tangent of the arc of half-edge h where it arrives at its end (the chord turned by +theta). */
Vec2 EndTangent(const Mesh& mesh, Index h);

/**
 * Total turning of the tangent along the boundary of face f: the arcs' turning (2 theta each)
 * plus the turn at each corner, taken in (-pi, pi]. 2 pi for a simple counter-clockwise cell
 * (-2 pi for the ghost of a free cluster); other multiples of 2 pi mean a boundary that loops.
 */
double CellTurning(const Mesh& mesh, Index f);

/** Signed (shoelace) area of a closed polygon. */
double PolygonArea(const std::vector<Vec2>& points);

/**
 * Unwrapped positions of the junctions of face f, in cycle order from its stored half-edge: the
 * first at its stored position, each next one reached through the chord of the film between.
 */
std::vector<Vec2> FacePolygon(const Mesh& mesh, Index f);

/** Area of a real face: its polygon plus the signed segments of its films. */
double CellArea(const Mesh& mesh, Index f);

/** Perimeter of a face: the sum of the arc lengths of its films. */
double CellPerimeter(const Mesh& mesh, Index f);

/**
 * Sets every real cell's target area to its area. Returns None, or the first cell whose area is
 * not positive (then nothing is changed after it).
 */
Index SetTargetAreasToAreas(Mesh& mesh);

/** Sum of the areas of the real cells. */
double TotalCellArea(const Mesh& mesh);

/**
 * Periodic: scales the target areas so that their exact sum is Lx*Ly to rounding (a compensated
 * sum and a fused residual; each target changes in proportion). A plain rescale by Lx*Ly over
 * the computed sum leaves the exact sum off by about sqrt(N) rounding errors, 3e-9 at 10^5 cells:
 * then no equilibrium meets every target to 1e-9. Free networks: nothing.
 */
void BalancePeriodicTargets(Mesh& mesh);

} // namespace foam

#endif
