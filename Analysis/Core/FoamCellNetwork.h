/**
 * @file FoamCellNetwork.h
 * @brief The cell network that the statistics read: cells, their sides, neighbours, areas.
 *
 * Any polygonal cell network reduces to this: ours (from a Mesh, exactly, with pressures and arc
 * lengths), or plain polygons (FoamCellNetworkVTK.h). A side is a film between two junctions;
 * its neighbour is the cell on its other side, or Outside (the ghost, or an unshared edge). A cell
 * with an Outside side is a boundary cell.
 */
#ifndef FoamCellNetwork_h
#define FoamCellNetwork_h

#include "FoamMesh.h"

#include <cstdint>
#include <vector>

namespace foam
{

struct CellNetwork
{
  static constexpr Index Outside = -1;
  bool periodic = false;
  /** Per cell. */
  std::vector<std::int64_t> id;          ///< BubbleId (or the cell's index when none is known)
  std::vector<std::vector<Index>> neighbours; ///< one entry per side: a cell index or Outside
  std::vector<double> area;
  std::vector<double> perimeter;
  /** Only from an exact network (hasPressures): pressures and the gas flux of FOAM-PHYSICS.md,
   *  sum_j (p_i - p_j) s_ij over the cell's films (the ghost included). */
  bool hasPressures = false;
  std::vector<double> pressure;
  std::vector<double> flux;
  /** Plain polygons only: points where more than three films meet (4-valent junctions, as a
   *  segmented photograph may have). A dry foam has none. */
  Index overTrivalent = 0;

  Index Cells() const { return static_cast<Index>(this->neighbours.size()); }
  int Sides(Index c) const { return static_cast<int>(this->neighbours[c].size()); }
  bool IsBoundary(Index c) const;
};

/** The network of a foam mesh (real cells in face order; the ghost is Outside). */
CellNetwork NetworkFromMesh(const Mesh& mesh);

} // namespace foam

#endif
