# FoamVTK::AnalysisCore (Core/): the VTK-free statistics; FoamVTK::Analysis: the vtkFoam* filters
# and tables over it.
add_subdirectory(Core)

add_library(FoamAnalysis
  VTK/FoamCellNetworkVTK.cxx
  VTK/FoamStatisticsTables.cxx
  VTK/vtkFoamCoarseningStatistics.cxx
  VTK/vtkFoamNetworkStatistics.cxx)
add_library(FoamVTK::Analysis ALIAS FoamAnalysis)
set_target_properties(FoamAnalysis PROPERTIES EXPORT_NAME Analysis OUTPUT_NAME foamvtk_analysis)
target_include_directories(FoamAnalysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/VTK>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK>)
target_link_libraries(FoamAnalysis
  PUBLIC FoamAnalysisCore FoamVTKLayer VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE VTK::FiltersCore $<BUILD_INTERFACE:foamvtk_warnings>)

install(TARGETS FoamAnalysisCore FoamAnalysis EXPORT FoamVTKTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB _analysis_headers Core/*.h VTK/*.h)
install(FILES ${_analysis_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK)
