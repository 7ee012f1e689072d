/**
 * @class   vtkFoamNetworkStatistics
 * @brief   Side-number statistics, Aboav-Weaire, Lewis and Desch of one polygonal cell network.
 *
 * Input: a vtkPolyData of polygons that share points: ours (the exact network is used), the
 * output of vtkVoronoi2D, a segmented photograph (FoamCellNetworkVTK.h). Boundary cells (touching
 * the ghost or an unshared edge) are left out unless IncludeBoundary is on; the summary says how
 * many.
 *
 * Output port 0: a vtkTable, one row per side number n (FoamStatisticsTables.h: p(n), m(n),
 * n m(n), <A_n>/<A>, <P_n>/<P> with their errors). Port 1: the summary table (quantity, value,
 * error, cells, note): <n>, mu2, hexagons, Aboav's a and alpha = a/6 with the fitted slope and
 * intercept beside 6a + mu2, Weaire's sum rule, the Lewis and Desch fits, and for our own
 * relaxed frames the instantaneous von Neumann check (gamma and kappa from FoamGamma/FoamKappa
 * field data, or set here). Port 2: the input with cell data `Sides` (side numbers of the
 * network) and `BoundaryCell`, and for those frames `VonNeumannRate` (-kappa sum_j (p_i - p_j)
 * s_ij) beside `VonNeumannLaw` ((2 pi/3) gamma kappa (n - 6)), cell by cell.
 */
#ifndef vtkFoamNetworkStatistics_h
#define vtkFoamNetworkStatistics_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkTableAlgorithm.h>

class FOAMVTKFILTERS_EXPORT vtkFoamNetworkStatistics : public vtkTableAlgorithm
{
public:
  static vtkFoamNetworkStatistics* New();
  vtkTypeMacro(vtkFoamNetworkStatistics, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Keep the boundary cells in the statistics (default off). */
  vtkSetMacro(IncludeBoundary, bool);
  vtkGetMacro(IncludeBoundary, bool);
  vtkBooleanMacro(IncludeBoundary, bool);
  ///@}

  ///@{
  /** gamma and kappa of the von Neumann check; NaN (default) or not positive: from the field
   *  data, if any. */
  vtkSetMacro(Gamma, double);
  vtkGetMacro(Gamma, double);
  vtkSetMacro(Kappa, double);
  vtkGetMacro(Kappa, double);
  ///@}

protected:
  vtkFoamNetworkStatistics();
  ~vtkFoamNetworkStatistics() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool IncludeBoundary = false;
  double Gamma;
  double Kappa;

private:
  vtkFoamNetworkStatistics(const vtkFoamNetworkStatistics&) = delete;
  void operator=(const vtkFoamNetworkStatistics&) = delete;
};

#endif
