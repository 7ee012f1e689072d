add_executable(foam foam/foam.cxx foam/FoamGenerateCommand.cxx foam/FoamRelaxCommand.cxx
  foam/FoamSimulateCommand.cxx
  foam/FoamSolverOptions.cxx
  foam/FoamExportCommand.cxx
  foam/FoamCheckCommand.cxx
  foam/FoamAnalyzeCommand.cxx
  foam/FoamRenderCommand.cxx
  foam/FoamMpi.cxx)
target_link_libraries(foam PRIVATE FoamVTK::Render FoamVTK::Analysis FoamVTK::VTK FoamVTK::Core Boost::program_options
  VTK::IOXML foamvtk_warnings)
# MPI (Debian: libopenmpi-dev): under mpirun, foam simulate --seeds divides an ensemble's runs
# between the ranks. Without MPI the program is the same, one rank.
option(FOAMVTK_USE_MPI "Build foam with MPI when it is found" ON)
if(FOAMVTK_USE_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(foam PRIVATE MPI::MPI_CXX)
  target_compile_definitions(foam PRIVATE FOAMVTK_HAVE_MPI)
  set_property(GLOBAL PROPERTY FOAMVTK_MPIEXEC "${MPIEXEC_EXECUTABLE}")
  message(STATUS "FoamVTK: foam with MPI (${MPIEXEC_EXECUTABLE})")
endif()
vtk_module_autoinit(TARGETS foam MODULES VTK::IOXML VTK::CommonDataModel)
install(TARGETS foam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
