/**
 * @file FoamTriangulate.h
 * @brief A simple polygon as triangles, and the triangles as one triangle strip.
 *
 * What the frames need so that any VTK reader draws and integrates a bubble exactly: VTK fills a
 * polygon as a fan from its first point, which covers a non-convex polygon wrongly (and about one
 * relaxed cell in eight is star-shaped from none of its points), whereas a triangle strip is drawn
 * and integrated triangle by triangle. A strip can hold any triangulation when it may repeat
 * points: a repeated point makes a degenerate triangle of zero area, which neither paints nor
 * counts.
 */
#ifndef FoamTriangulate_h
#define FoamTriangulate_h

#include "FoamMesh.h"

#include <array>
#include <vector>

namespace foam
{

/**
 * Triangulates a simple counter-clockwise polygon without adding points: a convex one (no
 * clockwise turn, by exact predicates) as a zig-zag, any other by a constrained Delaunay
 * triangulation (CGAL, exact predicates). Triangles are counter-clockwise triples of indices into
 * `polygon`. Returns false (and the fan from point 0) when the polygon is not simple: two points
 * coincide or two edges cross.
 */
bool TriangulatePolygon(const std::vector<Vec2>& polygon, std::vector<std::array<int, 3>>& triangles);

/**
 * One triangle strip (VTK's convention: triangle i of the strip is (s_i, s_i+1, s_i+2) for even i,
 * (s_i+1, s_i, s_i+2) for odd i) whose non-degenerate triangles are exactly `triangles`, each
 * once and in the orientation given, joined by degenerate triangles where they do not share an
 * edge. The triangles must form an edge-connected set in which an edge is shared by at most two.
 */
std::vector<int> TriangleStrip(const std::vector<std::array<int, 3>>& triangles);

} // namespace foam

#endif
