/**
 * @class   vtkFoamCoarseningStatistics
 * @brief   The scaling state and von Neumann rates of a coarsening time series.
 *
 * Input: a temporal vtkPolyData source (vtkFoamSource, vtkFoamSeriesReader on a .pvd, any
 * pipeline announcing TIME_STEPS) of cell networks with BubbleIds. The filter runs over every
 * input time step (VTK's CONTINUE_EXECUTING loop) and produces, once:
 *  - port 0, scaling: per frame time, step, cells, cells used, <A> (all cells), mu2, p(3..10),
 *    and the T1/T2 counts of the step (FoamStepT1/FoamStepT2 field data, -1 when unknown);
 *  - port 1, von Neumann: per side number, dA/dt between consecutive frames of the cells whose
 *    side number did not change, with its error and the law (2 pi/3) gamma kappa (n - 6) when
 *    FoamGamma and FoamKappa are known;
 *  - port 2, summary: the linear fit of <A>(t), the fitted von Neumann slope against n - 6
 *    beside the expected one.
 * Boundary cells are left out of p(n), mu2 and the rates unless IncludeBoundary is on.
 */
#ifndef vtkFoamCoarseningStatistics_h
#define vtkFoamCoarseningStatistics_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkTableAlgorithm.h>

#include <memory>
#include <vector>

class FOAMVTKFILTERS_EXPORT vtkFoamCoarseningStatistics : public vtkTableAlgorithm
{
public:
  static vtkFoamCoarseningStatistics* New();
  vtkTypeMacro(vtkFoamCoarseningStatistics, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Keep the boundary cells (default off). */
  vtkSetMacro(IncludeBoundary, bool);
  vtkGetMacro(IncludeBoundary, bool);
  vtkBooleanMacro(IncludeBoundary, bool);
  ///@}

protected:
  vtkFoamCoarseningStatistics();
  ~vtkFoamCoarseningStatistics() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool IncludeBoundary = false;

private:
  vtkFoamCoarseningStatistics(const vtkFoamCoarseningStatistics&) = delete;
  void operator=(const vtkFoamCoarseningStatistics&) = delete;
  struct Internals;
  std::unique_ptr<Internals> State;
};

#endif
