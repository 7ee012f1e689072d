# The VTK layer of the main tree (Foam/VTK, Analysis/VTK) as one VTK module, compiled against
# ParaView's VTK; the vtk* classes are wrapped for ParaView's server manager.
set(foam "${FOAMVTK_ROOT}/Foam/VTK")
set(analysis "${FOAMVTK_ROOT}/Analysis/VTK")
vtk_module_add_module(FoamVTK::Filters
  SOURCES
    "${foam}/vtkFoamSource.cxx"
    "${foam}/vtkFoamGenerator.cxx"
    "${foam}/vtkFoamRelax.cxx"
    "${foam}/vtkFoamSeriesReader.cxx"
    "${analysis}/vtkFoamNetworkStatistics.cxx"
    "${analysis}/vtkFoamCoarseningStatistics.cxx"
    "${foam}/FoamPolyData.cxx"
    "${foam}/FoamFrame.cxx"
    "${foam}/FoamNetworkFile.cxx"
    "${foam}/FoamXMLCheck.cxx"
    "${foam}/FoamTimeSeries.cxx"
    "${analysis}/FoamCellNetworkVTK.cxx"
    "${analysis}/FoamStatisticsTables.cxx"
  HEADERS
    "${foam}/vtkFoamSource.h"
    "${foam}/vtkFoamGenerator.h"
    "${foam}/vtkFoamRelax.h"
    "${analysis}/vtkFoamNetworkStatistics.h"
    "${analysis}/vtkFoamCoarseningStatistics.h"
  PRIVATE_HEADERS
    "${foam}/vtkFoamSeriesReader.h"
    "${foam}/FoamPolyData.h"
    "${foam}/FoamFrame.h"
    "${foam}/FoamNetworkFile.h"
    "${foam}/FoamXMLCheck.h"
    "${foam}/FoamTimeSeries.h"
    "${analysis}/FoamCellNetworkVTK.h"
    "${analysis}/FoamStatisticsTables.h")
vtk_module_include(FoamVTK::Filters PUBLIC "${foam}" "${analysis}")
vtk_module_link(FoamVTK::Filters PRIVATE FoamCore FoamAnalysisCore EXPAT::EXPAT ZLIB::ZLIB)
paraview_add_server_manager_xmls(XMLS FoamVTK.xml)
