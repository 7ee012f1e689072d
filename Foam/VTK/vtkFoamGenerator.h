/**
 * @class   vtkFoamGenerator
 * @brief   Source of initial 2D foam networks (random Voronoi, honeycombs, exact clusters).
 *
 * vtkFoamGenerator is a vtkPolyDataAlgorithm without inputs that produces the same networks as
 * `foam generate` (foam::GenerateNetwork): one polygon per cell, with the cell, point and field
 * arrays described in FoamPolyData.h, so that the output can be written with
 * vtkXMLPolyDataWriter and read back exactly. All lengths are scaled so that the mean cell area
 * is 1; the same parameters give the same output, byte for byte.
 *
 * @warning The double, triple and flower clusters exist with a free boundary only; a periodic
 * honeycomb needs nx * ny cells with nx >= 2 and an even ny >= 2. Impossible parameters make
 * RequestData report an error and produce nothing.
 *
 * @sa foam::GenerateNetwork, foam::MeshToPolyData
 */
#ifndef vtkFoamGenerator_h
#define vtkFoamGenerator_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkPolyDataAlgorithm.h>

class FOAMVTKFILTERS_EXPORT vtkFoamGenerator : public vtkPolyDataAlgorithm
{
public:
  static vtkFoamGenerator* New();
  vtkTypeMacro(vtkFoamGenerator, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum KindType
  {
    VORONOI = 0,
    HONEYCOMB,
    DOUBLE_BUBBLE,
    TRIPLE_BUBBLE,
    FLOWER
  };
  enum BoundaryType
  {
    FREE = 0,
    PERIODIC
  };

  ///@{
  /** Kind of network (default VORONOI). */
  vtkSetClampMacro(Kind, int, VORONOI, FLOWER);
  vtkGetMacro(Kind, int);
  ///@}

  ///@{
  /** Boundary: FREE (a cluster in the ghost bubble) or PERIODIC (default FREE). */
  vtkSetClampMacro(Boundary, int, FREE, PERIODIC);
  vtkGetMacro(Boundary, int);
  ///@}

  ///@{
  /** Number of cells for VORONOI and HONEYCOMB (default 1000). */
  vtkSetClampMacro(NumberOfCells, vtkIdType, 2, 20000000);
  vtkGetMacro(NumberOfCells, vtkIdType);
  ///@}

  ///@{
  /** Random seed, not negative (default 1). */
  vtkSetClampMacro(Seed, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(Seed, vtkIdType);
  ///@}

  ///@{
  /** Lloyd iterations for VORONOI (default 0). */
  vtkSetClampMacro(LloydIterations, int, 0, 100000);
  vtkGetMacro(LloydIterations, int);
  ///@}

  ///@{
  /** Coefficient of variation of log-normal factors on the target areas (default 0). */
  vtkSetClampMacro(Polydispersity, double, 0.0, 10.0);
  vtkGetMacro(Polydispersity, double);
  ///@}

  ///@{
  /** DOUBLE_BUBBLE: area of the second cell over the first (default 1). */
  vtkSetClampMacro(AreaRatio, double, 1e-6, 1e6);
  vtkGetMacro(AreaRatio, double);
  ///@}

  ///@{
  /** FLOWER: sides of the central cell (default 5). */
  vtkSetClampMacro(Sides, int, 3, 1000);
  vtkGetMacro(Sides, int);
  ///@}

  ///@{
  /** Pressure of the atmosphere, and the initial pressure of the cells (default 1). */
  vtkSetMacro(GhostPressure, double);
  vtkGetMacro(GhostPressure, double);
  ///@}

  ///@{
  /** Film tension for the Laplace pressures of the exact clusters (default 0.00025). */
  vtkSetMacro(Gamma, double);
  vtkGetMacro(Gamma, double);
  ///@}

protected:
  vtkFoamGenerator();
  ~vtkFoamGenerator() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Kind = VORONOI;
  int Boundary = FREE;
  vtkIdType NumberOfCells = 1000;
  vtkIdType Seed = 1;
  int LloydIterations = 0;
  double Polydispersity = 0.0;
  double AreaRatio = 1.0;
  int Sides = 5;
  double GhostPressure = 1.0;
  double Gamma = 0.00025;

private:
  vtkFoamGenerator(const vtkFoamGenerator&) = delete;
  void operator=(const vtkFoamGenerator&) = delete;
};

#endif
