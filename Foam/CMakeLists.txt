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
target_link_libraries(FoamVTKLayer
  PUBLIC FoamCore VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE VTK::FiltersCore VTK::IOXML EXPAT::EXPAT ZLIB::ZLIB $<BUILD_INTERFACE:foamvtk_warnings>)

install(TARGETS FoamCore FoamVTKLayer EXPORT FoamVTKTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB _foam_headers Core/*.h VTK/*.h)
install(FILES ${_foam_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK)
