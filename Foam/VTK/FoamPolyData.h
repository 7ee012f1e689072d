/**
 * @file FoamPolyData.h
 * @brief A foam network as a vtkPolyData, and back.
 *
 * Output (what ParaView shows): one cell per real bubble, a triangle strip that covers it
 * exactly (FoamTriangulate.h: a polygon would be filled as a fan from its first point, which
 * paints over the bubble's neighbours where a film bulges into it), whose boundary (CellOutline)
 * is the bubble's outline, counter-clockwise, with double precision points shared between
 * neighbouring cells; curved films are sampled by points along
 * their arcs (adaptively, at most MaxSampleAngle of turning between two points), shared by the two
 * cells they separate, at least the midpoint of every curved film, and close enough that no
 * sample chord strays more than MaxSampleDeviation
 * from its arc (so the polygons' areas are within (2/3) * MaxSampleDeviation * perimeter of the
 * exact cell areas; the strip's triangles add up to the outline's area to rounding). Periodic cells that cross the rectangle's edge are drawn unwrapped, whole,
 * each placed so that the mean of its junctions lies inside the rectangle.
 *  - cell data: BubbleId (the global ids), Sides, Area, TargetArea, Pressure, ExcessPressure
 *    (the active scalars: the pressure minus the ghost's, or minus the mean pressure when
 *    periodic), Perimeter (arc lengths), Boundary (1 when the cell touches the ghost)
 *  - point data: Junction (1 at a junction, 0 at a point that samples a curved film)
 *  - field data: FoamConventions (what the arrays mean and their units, in words), and the
 *    exact network (so that reading back gives an identical network):
 *    FoamFormatVersion, FoamBoundary (0 free, 1 periodic), FoamPeriod, FoamGhostPressure,
 *    FoamNextBubbleId, FoamJunctionPosition (V x 2), FoamFilmJunctions (E x 2: start and end
 *    junction of each film), FoamFilmCells (E x 2: cell on the left of the film and of its
 *    reverse; the ghost is cell number NumberOfCells), FoamFilmOffset (E x 2: lattice offset of
 *    the film's end), FoamFilmBulge (E: the bulge theta of FoamMesh.h).
 *
 * Input: a vtkPolyData with these field arrays is rebuilt exactly, after checking every array
 * (frames written as polygons, before the strips, read as well). A plain polygon network (or one
 * of triangle strips, each read as the polygon of its outline) without them (a Voronoi tessellation from another program, a segmented
 * photograph) is rebuilt from its shared edges: coincident points are merged, points where two
 * films meet are merged away (each run of edges between two junctions becoming one film, a
 * circular arc that keeps the area between the run and its chord), the outside becomes the ghost,
 * and anything that is not a trivalent cellular network is refused, saying where.
 */
#ifndef FoamPolyData_h
#define FoamPolyData_h

#include "FoamMesh.h"

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkPolyData;

namespace foam
{

constexpr int PolyDataFormatVersion = 1;

struct PolyDataOptions
{
  double MaxSampleAngle = 3.14159265358979323846 / 36.0; ///< turning between samples (5 degrees)
  double MaxSampleDeviation = 1e-4; ///< largest distance of a sample chord from its arc
};

/** The conventions of the arrays, in words (the FoamConventions field array of every output). */
const char* PolyDataConventions();

/** Number of straight pieces a film of bulge theta and chord length gets (see above): 1 for a
 *  straight film, else even. */
int ArcSegments(double theta, double chord, const PolyDataOptions& options = {});

/** The network as a polygon mesh with its arrays (see the file comment). */
vtkSmartPointer<vtkPolyData> MeshToPolyData(const Mesh& mesh, const PolyDataOptions& options = {});


/**
 * The outline of cell `cell` (a polygon: its points; a triangle strip: the boundary of its
 * non-degenerate triangles, which must be one closed loop, in the orientation of the strip's
 * triangles in VTK's convention). False with a one-line reason otherwise.
 */
bool CellOutline(vtkPolyData* data, vtkIdType cell, std::vector<vtkIdType>& outline, std::string* error);

/**
 * The data with every triangle strip replaced by the polygon of its outline, everything else
 * (points, vertices, lines, polygons, point, cell and field data; cell ids keep their order)
 * shared with the input; the input itself when it has no strips. Null with a one-line reason
 * when a strip refers to a missing point or has no single outline.
 */
vtkSmartPointer<vtkPolyData> StripsAsPolygons(vtkPolyData* data, std::string* error);

/** True when the poly data carries the exact network (the Foam* field arrays). */
bool HasFoamNetwork(vtkPolyData* data);

/**
 * Rebuilds a network: exactly from the Foam* field arrays if present, otherwise from the plain
 * polygons. Returns false with a one-line reason naming the problem.
 */
bool PolyDataToMesh(vtkPolyData* data, Mesh& out, std::string* error);

/** How plain polygons are read: as a free cluster, a periodic tessellation, or as found. */
enum class PlainBoundary
{
  Auto,    ///< periodic when every boundary edge repeats one period away, else free
  Free,    ///< always a free cluster in the atmosphere
  Periodic ///< a periodic tessellation written unwrapped; refused when no period fits
};

struct PlainImport
{
  PlainBoundary boundary = PlainBoundary::Auto;
};

/**
 * Rebuilds a network from plain polygons only (ignores the exact Foam* network). A periodic
 * tessellation written unwrapped (each cell once, in one piece, as our own periodic frames and
 * most periodic Voronoi programs write it) becomes a periodic network: its period is taken from
 * the FoamBoundary/FoamPeriod field arrays when present, else found from the boundary edges,
 * which must all repeat one period away. The result's boundary says which it was.
 */
bool PlainPolyDataToMesh(vtkPolyData* data, double ghostPressure, Mesh& out, std::string* error,
  const PlainImport& how = {});

/** True if every point is finite and all lie in the z = 0 plane; else a one-line reason. */
bool CheckPlanarPoints(vtkPolyData* data, std::string* error);

} // namespace foam

#endif
