/**
 * @file FoamVoronoi.h
 * @brief Voronoi networks from sites, through CGAL's Delaunay triangulations.
 *
 * The combinatorics come from CGAL; everything that decides indices and coordinates (the order of
 * the junctions, the start of each cycle, the circumcentres) is computed from the site indices
 * alone, so that the same sites give the same network, byte for byte, whatever CGAL's internal
 * order.
 */
#ifndef FoamVoronoi_h
#define FoamVoronoi_h

#include "FoamMesh.h"

#include <string>
#include <vector>

namespace foam
{

/**
 * A free cluster: the Voronoi cells of sites[0, numInside); the other sites must surround them
 * (they only shape the boundary cells). Films between an inside and an outside cell border the
 * ghost; the two-valent junctions this cut leaves are merged, each merged run of films becoming
 * one circular arc between its two junctions that keeps the cell's Voronoi area, up to a bulge of
 * maxBulge (beyond it the arc is capped and the cell keeps less). Cell i of the result is the
 * cell of site i, with id i. Target areas are the areas; pressures the ghost's.
 */
bool FreeVoronoiCluster(const std::vector<Vec2>& sites, std::size_t numInside,
  double ghostPressure, Mesh& out, std::string* error, double maxBulge = 3.14159265358979323846);

/**
 * A periodic Voronoi network of the sites in the square [0,L)^2, by CGAL's periodic 2D Delaunay
 * triangulation. When that is not a simplicial complex on the torus (few or clustered sites, where
 * CGAL keeps a 9-sheeted covering), a plane triangulation of 5 x 5 copies of the sites is used
 * instead. Fails when the network is not valid (e.g. a cell bordering itself).
 */
bool PeriodicVoronoi(const std::vector<Vec2>& sites, double L, Mesh& out, std::string* error);

/** One Lloyd step of a periodic network: each site moves to its cell's centroid (wrapped). */
bool PeriodicLloydStep(std::vector<Vec2>& sites, double L, std::string* error);

/** One entry of a cell's boundary cycle for BuildFromCycles. */
struct CycleEntry
{
  Index junction;      ///< the junction the film starts at
  Vec2 pos;            ///< unwrapped position of that junction in the cell's frame (periodic)
  std::uint64_t key;   ///< the two half-edges of a film carry the same key
  double bulge = 0.0;  ///< bulge of the film that starts here (for this cell's half-edge)
};

/**
 * Builds a network from the boundary cycles of its cells. Films pair up by key; a key seen once
 * borders the ghost (free) or is an error (periodic). Periodic offsets come from the unwrapped
 * positions. Cell i gets id i, its area as target area and the given pressure.
 */
bool BuildFromCycles(Boundary boundary, double lx, double ly, const std::vector<Vec2>& junctions,
  const std::vector<std::vector<CycleEntry>>& cycles, double pressure, Mesh& out,
  std::string* error);

} // namespace foam

#endif
