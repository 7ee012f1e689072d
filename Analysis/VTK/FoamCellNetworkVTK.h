/**
 * @file FoamCellNetworkVTK.h
 * @brief A CellNetwork from any vtkPolyData of polygons (or triangle strips, each read as the
 * polygon of its outline: our frames draw every bubble as one).
 *
 * Our own files (the Foam* field arrays) give their exact network (FoamPolyData.h), with pressures,
 * and a periodic foam has no boundary cells. Any other polygon network (vtkVoronoi2D, a segmented
 * photograph) is read from its shared edges: points closer than 1e-10 of the bounding box's
 * diagonal are merged (vtkVoronoi2D writes every tile with its own points), each edge must
 * be shared by at most two polygons, an unshared edge is on the outside. Where point data
 * `Junction` exists, the edges between two junctions are one side; otherwise a side is a run of
 * consecutive edges shared with the same neighbour (so a sampled curved film still counts once).
 * Areas are the polygons' areas, perimeters their lengths; `BubbleId` cell data gives the ids.
 */
#ifndef FoamCellNetworkVTK_h
#define FoamCellNetworkVTK_h

#include "FoamCellNetwork.h"
#include "FoamStatistics.h"

#include <string>

class vtkPolyData;

namespace foam
{

/** False with a one-line reason when the data is no cell network. */
bool NetworkFromPolyData(vtkPolyData* data, CellNetwork& out, std::string* error);

/**
 * A frame of a series for SeriesAccumulator: its network, and from its field data FoamTime (else
 * `time`), FoamStep, FoamGamma, FoamKappa, FoamStepT1/T2 and FoamTotalT1/T2 (unknown: -1).
 */
bool SeriesFrameFromPolyData(vtkPolyData* data, double time, SeriesFrame& out, std::string* error);

} // namespace foam

#endif
