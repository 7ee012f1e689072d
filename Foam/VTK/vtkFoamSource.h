/**
 * @class   vtkFoamSource
 * @brief   The coarsening foam as a VTK time source: one frame per time step.
 *
 * vtkFoamSource is a vtkPolyDataAlgorithm without inputs. Its start is a random network
 * (NumberOfCells, Boundary, Seed, LloydIterations, Polydispersity, as vtkFoamGenerator) or, when
 * FileName is set, the network of a .vtp file (ours, e.g. a saved frame, or plain polygons), brought
 * to equilibrium. From there it runs the coarsening of foam::CoarseningRun (FoamCoarseningRun.h,
 * the same run as `foam simulate`): gas exchange (GasModel IMPOSED, DIFFUSION or
 * NO_GAS_EXCHANGE), T1/T2 events, equilibrium.
 *
 * It announces TIME_STEPS 0, dt, ..., NumberOfSteps * dt (and TIME_RANGE) and answers a request
 * for time t with the frame of step round(t / dt), computed forward from the nearest frame it has
 * already computed before it. Computed frames are kept (up to MaximumCachedFrames, then every
 * other one is dropped), so stepping back and forth in ParaView is cheap, and the frames are the
 * same whatever order the times are asked in. Changing a parameter discards the frames. If the
 * run ends before the requested step (a double bubble is left, or a step does not reach
 * equilibrium, which is also reported as a warning), the last frame is produced; its FoamStep and
 * FoamTime say which it is.
 *
 * Output port 0: the foam, as foam::MeshToPolyData makes it (curved films sampled, shared points,
 * point data Junction; cell data BubbleId, Sides, Area, TargetArea, Pressure, Perimeter,
 * Boundary; the exact network as Foam* field data) plus the run's field data (FoamFrame.h: time,
 * step, parameters, solver report, T1/T2 counts of the step and of the run).
 * Output port 1: the films as polylines with Curvature, Length and BubbleIds (foam::FilmsPolyData),
 * with the same FoamTime and FoamStep.
 *
 * Impossible parameters (gamma, kappa, dt, T1Distance or T2Area not positive, an unreadable file, a
 * start that does not reach equilibrium) make RequestData report an error and produce nothing.
 *
 * @sa vtkFoamGenerator, foam::CoarseningStep, foam::TimeSeriesWriter
 */
#ifndef vtkFoamSource_h
#define vtkFoamSource_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkPolyDataAlgorithm.h>

#include <memory>

namespace foam
{
struct CoarseningOptions;
}

class FOAMVTKFILTERS_EXPORT vtkFoamSource : public vtkPolyDataAlgorithm
{
public:
  static vtkFoamSource* New();
  vtkTypeMacro(vtkFoamSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum BoundaryType
  {
    FREE = 0,
    PERIODIC
  };
  enum GasModelType
  {
    IMPOSED = 0,
    DIFFUSION,
    NO_GAS_EXCHANGE
  };

  ///@{
  /** Start from this .vtp file instead of a random network (default: none). */
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /** Random start: cells, boundary, seed, Lloyd iterations, polydispersity (as vtkFoamGenerator). */
  vtkSetClampMacro(NumberOfCells, vtkIdType, 3, 20000000);
  vtkGetMacro(NumberOfCells, vtkIdType);
  vtkSetClampMacro(Boundary, int, FREE, PERIODIC);
  vtkGetMacro(Boundary, int);
  vtkSetClampMacro(Seed, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(Seed, vtkIdType);
  vtkSetClampMacro(LloydIterations, int, 0, 100000);
  vtkGetMacro(LloydIterations, int);
  vtkSetClampMacro(Polydispersity, double, 0.0, 10.0);
  vtkGetMacro(Polydispersity, double);
  ///@}

  ///@{
  /** Gas exchange: IMPOSED (the paper's eq. 14), DIFFUSION or NO_GAS_EXCHANGE (default IMPOSED). */
  vtkSetClampMacro(GasModel, int, IMPOSED, NO_GAS_EXCHANGE);
  vtkGetMacro(GasModel, int);
  ///@}

  ///@{
  /** Film tension gamma (default 0.00025), diffusion constant kappa (default 100), time step dt
   *  (default 1), T_dist (default 0.05), T_area (default 0.05). All must be positive. */
  vtkSetMacro(Gamma, double);
  vtkGetMacro(Gamma, double);
  vtkSetMacro(Kappa, double);
  vtkGetMacro(Kappa, double);
  vtkSetMacro(TimeStep, double);
  vtkGetMacro(TimeStep, double);
  vtkSetMacro(T1Distance, double);
  vtkGetMacro(T1Distance, double);
  vtkSetMacro(T2Area, double);
  vtkGetMacro(T2Area, double);
  ///@}

  ///@{
  /** Pressure of the atmosphere for free networks; NaN (default) keeps the start's (1 for a random
   *  start). */
  vtkSetMacro(GhostPressure, double);
  vtkGetMacro(GhostPressure, double);
  ///@}

  ///@{
  /** Equilibrium tolerances (defaults 1e-9 relative area, 1e-7 rad) and Newton iterations per
   *  step (default 100). */
  vtkSetMacro(AreaTolerance, double);
  vtkGetMacro(AreaTolerance, double);
  vtkSetMacro(AngleTolerance, double);
  vtkGetMacro(AngleTolerance, double);
  vtkSetClampMacro(MaximumIterations, int, 1, 1000000);
  vtkGetMacro(MaximumIterations, int);
  ///@}

  ///@{
  /** Steps announced as TIME_STEPS (default 100). */
  vtkSetClampMacro(NumberOfSteps, int, 0, 100000000);
  vtkGetMacro(NumberOfSteps, int);
  ///@}

  ///@{
  /** Frames kept in memory (default 200; at least 2). Each takes about 250 bytes per cell. */
  vtkSetClampMacro(MaximumCachedFrames, int, 2, 100000000);
  vtkGetMacro(MaximumCachedFrames, int);
  ///@}

  /** Frames in memory now, and the last step computed (-1 before the first update). */
  int GetNumberOfCachedFrames() const;
  int GetLastComputedStep() const;
  /** Steps computed since the frames were last discarded (for tests of the cache). */
  vtkGetMacro(StepsComputed, int);

protected:
  vtkFoamSource();
  ~vtkFoamSource() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /** The run's options from the parameters. */
  foam::CoarseningOptions CoarseningOptions() const;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  vtkIdType NumberOfCells = 1000;
  int Boundary = FREE;
  vtkIdType Seed = 1;
  int LloydIterations = 0;
  double Polydispersity = 0.0;
  int GasModel = IMPOSED;
  double Gamma = 0.00025;
  double Kappa = 100.0;
  double TimeStep = 1.0;
  double T1Distance = 0.05;
  double T2Area = 0.05;
  double GhostPressure;
  double AreaTolerance = 1e-9;
  double AngleTolerance = 1e-7;
  int MaximumIterations = 100;
  int NumberOfSteps = 100;
  int MaximumCachedFrames = 200;
  int StepsComputed = 0;

private:
  vtkFoamSource(const vtkFoamSource&) = delete;
  void operator=(const vtkFoamSource&) = delete;
  struct Cache;
  std::unique_ptr<Cache> Frames;
};

#endif
