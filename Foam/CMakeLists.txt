add_subdirectory(Core)

# Foam::VTK: the thin VTK layer (vtkPolyData conversion, .vtp files).
add_library(FoamVTKLayer
  VTK/FoamPolyData.cxx
  VTK/FoamFrame.cxx
  VTK/FoamNetworkFile.cxx
  VTK/FoamXMLCheck.cxx
  VTK/FoamTimeSeries.cxx
  VTK/vtkFoamGenerator.cxx
  VTK/vtkFoamRelax.cxx
  VTK/vtkFoamSeriesReader.cxx
  VTK/vtkFoamSource.cxx)
add_library(FoamVTK::VTK ALIAS FoamVTKLayer)
set_target_properties(FoamVTKLayer PROPERTIES EXPORT_NAME VTK OUTPUT_NAME foamvtk_vtk)
target_include_directories(FoamVTKLayer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/VTK>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK>)
# The export macro of the vtk* classes: the header that vtk_module_add_module writes for the
# ParaView plugin's module FoamVTK::Filters (ParaView/Plugin/Filters), made here for this tree.
include(GenerateExportHeader)
generate_export_header(FoamVTKLayer BASE_NAME FoamVTKFilters
  EXPORT_MACRO_NAME FOAMVTKFILTERS_EXPORT
  EXPORT_FILE_NAME "${CMAKE_CURRENT_BINARY_DIR}/include/FoamVTKFiltersModule.h")
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(FoamVTKLayer PUBLIC FOAMVTKFILTERS_STATIC_DEFINE)
endif()
target_include_directories(FoamVTKLayer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_link_libraries(FoamVTKLayer
  PUBLIC FoamCore VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE VTK::FiltersCore VTK::IOXML EXPAT::EXPAT ZLIB::ZLIB $<BUILD_INTERFACE:foamvtk_warnings>)

install(TARGETS FoamCore FoamVTKLayer EXPORT FoamVTKTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB _foam_headers Core/*.h VTK/*.h)
install(FILES ${_foam_headers} "${CMAKE_CURRENT_BINARY_DIR}/include/FoamVTKFiltersModule.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK)
