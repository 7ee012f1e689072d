/**
 * @class   vtkFoamRelax
 * @brief   Brings any polygonal cell network to the equilibrium of its target areas.
 *
 * Input: a vtkPolyData of polygons: ours (the exact network of its Foam* field data), or plain
 * polygons from any program (a Voronoi tessellation, a segmented image; rebuilt from the shared
 * edges as foam::PolyDataToMesh does, periodic ones as a torus, target areas from a TargetArea
 * cell array or the polygons' areas). Output: the equilibrium (films circular arcs, 120 degrees
 * at every junction, each cell at its target area) as foam::MeshToPolyData makes it, with
 * FoamGamma and the solver's report (FoamRelaxConverged, iterations, errors, T1 flips, energy;
 * foam::AddReportFieldData) in its field data: the saddle-point Newton solver of `foam relax`,
 * with T1 flips of films shorter than T1Distance (0: none).
 *
 * A network that is not trivalent or not cellular, or impossible parameters, make RequestData
 * report the reason (vtkErrorMacro) and produce nothing; a network that does not reach the
 * tolerances within MaximumIterations is produced as reached, with a warning.
 *
 * @sa vtkFoamSource, foam::RelaxNewton
 */
#ifndef vtkFoamRelax_h
#define vtkFoamRelax_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkPolyDataAlgorithm.h>

class FOAMVTKFILTERS_EXPORT vtkFoamRelax : public vtkPolyDataAlgorithm
{
public:
  static vtkFoamRelax* New();
  vtkTypeMacro(vtkFoamRelax, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Film tension (default 0.00025, the paper's). */
  vtkSetMacro(Gamma, double);
  vtkGetMacro(Gamma, double);
  ///@}

  ///@{
  /** Films shorter than this flip (T1); 0: no flips (default 0.05). */
  vtkSetMacro(T1Distance, double);
  vtkGetMacro(T1Distance, double);
  ///@}

  ///@{
  /** Tolerances: largest relative area error (default 1e-9), largest angle error in radians
   *  (default 1e-7, as `foam relax --angle-tolerance`). */
  vtkSetMacro(AreaTolerance, double);
  vtkGetMacro(AreaTolerance, double);
  vtkSetMacro(AngleTolerance, double);
  vtkGetMacro(AngleTolerance, double);
  ///@}

  ///@{
  /** Newton iterations at most (default 200). */
  vtkSetClampMacro(MaximumIterations, int, 1, 1000000);
  vtkGetMacro(MaximumIterations, int);
  ///@}

protected:
  vtkFoamRelax();
  ~vtkFoamRelax() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkFoamRelax(const vtkFoamRelax&) = delete;
  void operator=(const vtkFoamRelax&) = delete;

  double Gamma = 0.00025;
  double T1Distance = 0.05;
  double AreaTolerance = 1e-9;
  double AngleTolerance = 1e-7;
  int MaximumIterations = 200;
};

#endif
