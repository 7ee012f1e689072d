/**
 * @file FoamMesh.h
 * @brief The cellular network of a 2D dry foam: cells (faces), films (edges), junctions (vertices).
 *
 * A half-edge structure with constant-time adjacency. Edge e owns the half-edges 2e and 2e+1, so
 * twin(h) = h ^ 1. Every face is a counter-clockwise cycle of half-edges (the face lies to the left
 * of each of its half-edges). Every junction is trivalent.
 *
 * Boundaries (../shared/FOAM-PHYSICS.md):
 *  - Free: one extra face, the ghost bubble (the atmosphere), borders the outer films of the
 *    cluster. By convention the ghost is the last face. It has a pressure and no area constraint.
 *  - Periodic: a rectangle Lx by Ly on a torus, no ghost. Each half-edge carries the lattice offset
 *    (ox, oy) of its end junction: the end lies at pos(dest) + (ox*Lx, oy*Ly) when the start lies
 *    at pos(origin). The offsets of a face add up to zero, and twin offsets are opposite.
 *
 * Films are circular arcs. A film is stored by its chord (its two junctions) and its bulge theta,
 * the signed angle between the chord and the arc's tangent at either end, in (-pi, pi): half the
 * turning of the arc. For half-edge h, bulge(h) > 0 means the arc lies to the right of the chord
 * origin->dest, i.e. outside face(h), which then gains the circular segment. theta = pi/2 is a
 * semicircle; the outer film of a symmetric double bubble has theta = 2*pi/3 (it turns by 240
 * degrees). bulge(twin(h)) = -bulge(h).
 *
 * Each real cell has a persistent integer id (BubbleId) that is never reused: new ids come from
 * nextId.
 */
#ifndef FoamMesh_h
#define FoamMesh_h

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace foam
{

using Index = std::int32_t;
constexpr Index None = -1;

/** A plain 2D vector (storage type of the mesh; solvers may map it to Eigen). */
struct Vec2
{
  double x = 0.0;
  double y = 0.0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return { a.x + b.x, a.y + b.y }; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return { a.x - b.x, a.y - b.y }; }
inline Vec2 operator*(double s, Vec2 a) { return { s * a.x, s * a.y }; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/** |a|. Not std::hypot: that guards against overflow at a cost (glibc's was 5% of a raw
 *  10,000-cell relax), and a network's lengths are nowhere near 1e154. */
inline double Norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

enum class Boundary
{
  Free,
  Periodic
};

const char* BoundaryName(Boundary b);

struct HalfEdge
{
  Index origin = None; ///< junction it starts at
  Index face = None;   ///< face on its left
  Index next = None;   ///< next half-edge of the same face (counter-clockwise)
  Index prev = None;   ///< previous half-edge of the same face
  std::int32_t ox = 0; ///< lattice offset of its end (periodic only)
  std::int32_t oy = 0;
};

struct Junction
{
  Vec2 pos;             ///< position (inside [0,Lx)x[0,Ly) for periodic networks)
  Index halfEdge = None; ///< one outgoing half-edge
};

struct Cell
{
  Index halfEdge = None;  ///< one half-edge of its boundary cycle
  double pressure = 1.0;  ///< pressure (the ghost's is the atmosphere's)
  double targetArea = 0.0; ///< target area A* (unused for the ghost)
  std::int64_t id = -1;   ///< persistent BubbleId (-1 for the ghost)
};

class Mesh
{
public:
  Boundary boundary = Boundary::Free;
  double lx = 0.0; ///< period in x (periodic only)
  double ly = 0.0; ///< period in y (periodic only)
  Index ghost = None; ///< index of the ghost face (free), None (periodic)
  std::int64_t nextId = 0; ///< next free BubbleId

  std::vector<Junction> junctions;
  std::vector<HalfEdge> halfEdges; ///< 2 per film
  std::vector<double> bulges;      ///< one per film, for its half-edge 2e
  std::vector<Cell> cells;         ///< all faces, the ghost included (last)

  // Sizes.
  Index NumberOfJunctions() const { return static_cast<Index>(junctions.size()); }
  Index NumberOfFilms() const { return static_cast<Index>(bulges.size()); }
  Index NumberOfHalfEdges() const { return static_cast<Index>(halfEdges.size()); }
  Index NumberOfFaces() const { return static_cast<Index>(cells.size()); }
  /** Real cells: all faces but the ghost. */
  Index NumberOfCells() const { return NumberOfFaces() - (ghost == None ? 0 : 1); }
  bool IsGhost(Index f) const { return f == ghost; }
  bool IsPeriodic() const { return boundary == Boundary::Periodic; }

  // Adjacency, all constant time.
  static Index Twin(Index h) { return h ^ 1; }
  static Index FilmOf(Index h) { return h >> 1; }
  Index Next(Index h) const { return halfEdges[h].next; }
  Index Prev(Index h) const { return halfEdges[h].prev; }
  Index Origin(Index h) const { return halfEdges[h].origin; }
  Index Dest(Index h) const { return halfEdges[Twin(h)].origin; }
  Index Face(Index h) const { return halfEdges[h].face; }
  /** Next outgoing half-edge around the origin of h (clockwise). */
  Index NextAround(Index h) const { return Next(Twin(h)); }
  double Bulge(Index h) const { return (h & 1) ? -bulges[h >> 1] : bulges[h >> 1]; }
  void SetBulge(Index h, double theta) { bulges[h >> 1] = (h & 1) ? -theta : theta; }
  /** Lattice offset of the end of h as a vector (zero for free networks). */
  Vec2 OffsetVector(Index h) const
  {
    return { halfEdges[h].ox * lx, halfEdges[h].oy * ly };
  }
  /** Chord vector of h: from its origin to its (unwrapped) end. */
  Vec2 Chord(Index h) const
  {
    return junctions[Dest(h)].pos + OffsetVector(h) - junctions[Origin(h)].pos;
  }
  /** Number of sides (films) of face f. */
  int Sides(Index f) const;
  /** The half-edges of face f in order, starting at its stored half-edge. */
  std::vector<Index> FaceHalfEdges(Index f) const;
  /** The smallest half-edge index of the cycle of f (a start independent of storage). */
  Index CanonicalHalfEdge(Index f) const;

  /** A new persistent id (never reused). */
  std::int64_t NewId() { return nextId++; }

  /**
   * Scales all lengths by s: positions, periods, target areas (by s^2). Bulges are unchanged, and
   * pressure differences (from the ghost's pressure, or from the mean when periodic) are divided
   * by s, so that an equilibrium stays one (Laplace: dp = 2 gamma k).
   */
  void Scale(double s);

  /**
   * Sets every face's stored half-edge to the smallest of its cycle and every junction's to its
   * smallest outgoing one, as MeshBuilder does: then a network written and read back is the same
   * in memory, so that a run resumed from a file repeats the run that wrote it exactly.
   */
  void CanonicalizeStoredHalfEdges();

  /** Periodic: moves junction v back into the rectangle, keeping its films (offsets follow). */
  void WrapJunction(Index v);
};

/**
 * Equality of two networks as networks: topology (origins, faces, next, offsets), positions,
 * bulges, pressures, target areas, ids, boundary, periods, ghost and next id. The choice of each
 * face's and junction's stored half-edge is not compared (it carries no information).
 * On difference, `why` (if given) names the first element that differs.
 */
bool SameNetwork(const Mesh& a, const Mesh& b, std::string* why = nullptr);

/**
 * Builds a Mesh from junctions, films and the half-edge cycles of the real cells. The half-edges
 * left over form the ghost (free networks); periodic networks must use every half-edge.
 * Build() links next/prev, sets the stored half-edges canonically (the smallest index of each
 * cycle, the smallest outgoing half-edge of each junction) and validates the result.
 */
class MeshBuilder
{
public:
  MeshBuilder(Boundary boundary, double lx = 0.0, double ly = 0.0);

  /** Reserves room (optional; saves reallocation for large networks). */
  void Reserve(std::size_t junctions, std::size_t films, std::size_t cells);
  Index AddJunction(Vec2 pos);
  /** A film from a to b (its half-edge 2e goes a->b) with the lattice offset of b and a bulge. */
  Index AddFilm(Index a, Index b, int ox = 0, int oy = 0, double bulge = 0.0);
  /** A real cell bounded by the given counter-clockwise cycle of half-edges. */
  Index AddCell(const std::vector<Index>& cycle, double targetArea, double pressure,
    std::int64_t id);
  void SetGhostPressure(double p) { this->GhostPressure = p; }
  void SetNextId(std::int64_t id) { this->NextId = id; }

  /** Builds and validates. Returns false with a one-line reason on failure. */
  bool Build(Mesh& out, std::string* error);

private:
  Mesh M;
  std::vector<std::vector<Index>> Cycles;
  double GhostPressure = 1.0;
  std::int64_t NextId = -1;
};

} // namespace foam

#endif
