# FoamVTK::AnalysisCore: the VTK-free statistics (side numbers, Aboav-Weaire, Lewis, von Neumann,
# scaling state); also built by the ParaView plugin's project.
add_library(FoamAnalysisCore
  FoamCellNetwork.cxx
  FoamEnsemble.cxx
  FoamStatistics.cxx)
add_library(FoamVTK::AnalysisCore ALIAS FoamAnalysisCore)
set_target_properties(FoamAnalysisCore PROPERTIES EXPORT_NAME AnalysisCore OUTPUT_NAME foamvtk_analysis_core)
target_include_directories(FoamAnalysisCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK>)
target_link_libraries(FoamAnalysisCore PUBLIC FoamCore PRIVATE $<BUILD_INTERFACE:foamvtk_warnings>)

