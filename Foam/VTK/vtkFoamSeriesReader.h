/**
 * @class   vtkFoamSeriesReader
 * @brief   Reads a .pvd series of .vtp frames as a temporal vtkPolyData source.
 *
 * VTK itself has no .pvd reader (ParaView's vtkPVDReader is not part of VTK 9.1). This reader
 * announces the times the .pvd lists as TIME_STEPS and answers a request for time t with the
 * last frame at or before t (the first frame before the first time), read with
 * vtkXMLPolyDataReader; DATA_TIME_STEP is that frame's time. A frame that cannot be read is an
 * error.
 */
#ifndef vtkFoamSeriesReader_h
#define vtkFoamSeriesReader_h

#include "FoamVTKFiltersModule.h" // the export macro (VTK module FoamVTK::Filters)

#include <vtkPolyDataAlgorithm.h>

#include <memory>

class FOAMVTKFILTERS_EXPORT vtkFoamSeriesReader : public vtkPolyDataAlgorithm
{
public:
  static vtkFoamSeriesReader* New();
  vtkTypeMacro(vtkFoamSeriesReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The .pvd file. */
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /** Frames listed (after RequestInformation). */
  int GetNumberOfFrames() const;

protected:
  vtkFoamSeriesReader();
  ~vtkFoamSeriesReader() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;

private:
  vtkFoamSeriesReader(const vtkFoamSeriesReader&) = delete;
  void operator=(const vtkFoamSeriesReader&) = delete;
  struct Index;
  std::unique_ptr<Index> Frames;
};

#endif
