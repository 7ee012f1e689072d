add_executable(foam foam/foam.cxx foam/FoamGenerateCommand.cxx foam/FoamRelaxCommand.cxx
  foam/FoamSimulateCommand.cxx
  foam/FoamSolverOptions.cxx
  foam/FoamExportCommand.cxx
  foam/FoamCheckCommand.cxx
  foam/FoamAnalyzeCommand.cxx
  foam/FoamRenderCommand.cxx)
target_link_libraries(foam PRIVATE FoamVTK::Render FoamVTK::Analysis FoamVTK::VTK FoamVTK::Core Boost::program_options
  VTK::IOXML foamvtk_warnings)
vtk_module_autoinit(TARGETS foam MODULES VTK::IOXML VTK::CommonDataModel)
install(TARGETS foam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
