/**
 * @file FoamFrame.h
 * @brief A frame of a coarsening run as VTK data: the foam with its run's field data, and the
 * films as polylines.
 */
#ifndef FoamFrame_h
#define FoamFrame_h

#include "FoamCoarsening.h"
#include "FoamCoarseningRun.h"
#include "FoamPolyData.h"

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <vector>

class vtkPolyData;

namespace foam
{

/** Where a frame is in its run and what its step did. */
struct FrameInfo
{
  int step = 0;
  double time = 0.0;
  StepReport report;       ///< the step that led to this frame (for step 0: the start's solve)
  CoarseningRun::Totals totals; ///< T1 flips, removals, vanished cells since the run's start
};

/** The frame of a run's current state. */
FrameInfo InfoOf(const CoarseningRun& run);

/** What a frame of a run says about that run (the field data AddFrameFieldData writes). */
struct RunParameters
{
  bool present = false; ///< the frame has the run's parameters (a frame of foam simulate)
  GasExchange gas;
  double gamma = 0.0, dt = 0.0, tDist = 0.0, tArea = 0.0;
  int step = 0;         ///< FoamStep (0 if absent)
  double time = 0.0;    ///< FoamTime (0 if absent)
  /** FoamTotalT1, FoamTotalT2, FoamTotalVanishedBySides (0 and empty if absent). */
  CoarseningRun::Totals totals;
};
RunParameters ReadRunParameters(vtkPolyData* frame);

/** The most tuples FoamTotalVanishedBySides may have (side numbers 0 to this - 1). */
constexpr vtkIdType MaxVanishedSides = 1024;
/** A frame's FoamTotalVanishedBySides (whole non-negative counts, 1 to MaxVanishedSides of
 *  them), or empty when the frame has none or it is not that. */
std::vector<long long> ReadVanishedBySides(vtkPolyData* frame);

/**
 * Adds a solve's report as field data: FoamRelaxConverged, FoamRelaxIterations, FoamRelaxSeconds,
 * FoamRelaxMax/MeanAreaError, FoamRelaxMax/MeanAngleErrorDegrees, FoamRelaxEnergy,
 * FoamRelaxT1Flips, FoamRelaxT1Refused, FoamRelaxT1FlipBacks, FoamRelaxT1Batches,
 * FoamRelaxVanishedCells (cells the solve's flips left small with two or three sides, removed in
 * it; counted in the step's FoamStepT2 and FoamStepLenses too), FoamRelaxFactorizations, FoamRelaxFallback, FoamRelaxStages (0, or the stages of the targets
 * in which a failed saddle-point solve reached them), FoamRelaxStartEstimated (1 when the start's
 * equal pressures were replaced by EstimateStartPressures' pressures and arcs, else 0).
 */
void AddReportFieldData(vtkPolyData* data, const EquilibriumReport& report);

/**
 * Adds the run's field data: FoamTime, FoamStep, FoamGasModel, FoamGamma, FoamKappa,
 * FoamVonNeumannSlope ((2 pi / 3) gamma kappa, 0 without exchange), FoamDt,
 * FoamTDist, FoamTArea, FoamStepT1, FoamStepT2, FoamStepLenses, FoamStepCollapses,
 * FoamStepRefused, FoamStepParts (1, or the parts of dt the step was made in after the whole
 * step failed), FoamTotalT1, FoamTotalT2, FoamTotalVanishedBySides (tuple n: the cells that
 * vanished since the run's start with n sides at the start of their last step; at least 4
 * tuples) and the solver report (AddReportFieldData).
 */
void AddFrameFieldData(vtkPolyData* data, const CoarseningOptions& options, const FrameInfo& frame);

/** The foam (MeshToPolyData) with the frame's field data. */
vtkSmartPointer<vtkPolyData> FramePolyData(
  const Mesh& mesh, const CoarseningOptions& options, const FrameInfo& frame);

/**
 * The films as polylines, one per film, sampled along the arc as MeshToPolyData samples it
 * (periodic films unwrapped from their start junction), with cell data Curvature (signed:
 * 2 sin(theta) / L, positive when the film bulges out of its first cell, which then has the
 * higher pressure at equilibrium), Length (arc length) and BubbleIds (2 components: the cell on
 * the left of the film's direction and the one on its right; the ghost is -1), and point data
 * Junction.
 */
vtkSmartPointer<vtkPolyData> FilmsPolyData(const Mesh& mesh, const PolyDataOptions& options = {});

/**
 * True when `films` is the films of `mesh` as FilmsPolyData writes them: one polyline per film
 * and nothing else, finite points, Curvature and Length (finite, lengths positive) and BubbleIds
 * (bubbles of the network, or -1 for the ghost) for every line. Else false with a one-line reason.
 */
bool CheckFilmsPolyData(vtkPolyData* films, const Mesh& mesh, std::string* error);

} // namespace foam

#endif
