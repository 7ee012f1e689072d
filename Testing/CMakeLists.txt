include(GoogleTest)

set(FOAMVTK_DATA_DIR ${PROJECT_SOURCE_DIR}/Data)

add_executable(FoamCoreTests
  Cxx/TestFoamCoarsening.cxx
  Cxx/TestFoamMesh.cxx
  Cxx/TestFoamNewton.cxx
  Cxx/TestFoamParallel.cxx
  Cxx/TestFoamSaddlePoint.cxx
  Cxx/TestFoamEquilibrium.cxx
  Cxx/TestFoamGeometry.cxx
  Cxx/TestFoamGenerators.cxx
  Cxx/TestFoamTopology.cxx
  Cxx/TestFoamTriangulate.cxx)
target_link_libraries(FoamCoreTests PRIVATE FoamVTK::Core GTest::gtest_main foamvtk_warnings)
gtest_discover_tests(FoamCoreTests DISCOVERY_TIMEOUT 60)

add_executable(FoamVTKTests
  Cxx/TestFoamEvolver.cxx
  Cxx/TestFoamPolyData.cxx
  Cxx/TestFoamXMLCheck.cxx
  Cxx/TestvtkFoamGenerator.cxx
  Cxx/TestvtkFoamRelax.cxx
  Cxx/TestvtkFoamSource.cxx)
target_link_libraries(FoamVTKTests PRIVATE FoamVTK::VTK FoamVTK::Core GTest::gtest_main
  VTK::IOXML VTK::FiltersCore foamvtk_warnings)
target_compile_definitions(FoamVTKTests PRIVATE
  FOAMVTK_DATA_DIR="${FOAMVTK_DATA_DIR}" FOAMVTK_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
vtk_module_autoinit(TARGETS FoamVTKTests MODULES VTK::IOXML VTK::CommonDataModel)
gtest_discover_tests(FoamVTKTests DISCOVERY_TIMEOUT 60)

add_executable(FoamAnalysisTests Cxx/TestFoamAnalysis.cxx)
target_link_libraries(FoamAnalysisTests PRIVATE FoamVTK::Analysis FoamVTK::VTK FoamVTK::Core
  GTest::gtest_main VTK::IOXML VTK::FiltersCore foamvtk_warnings)
vtk_module_autoinit(TARGETS FoamAnalysisTests MODULES VTK::IOXML VTK::CommonDataModel)
gtest_discover_tests(FoamAnalysisTests DISCOVERY_TIMEOUT 60)

add_executable(FoamRenderTests Cxx/TestFoamRender.cxx)
target_link_libraries(FoamRenderTests PRIVATE FoamVTK::Render FoamVTK::Core PkgConfig::FOAMVTK_CAIRO
  VTK::IOXMLParser GTest::gtest_main foamvtk_warnings)
gtest_discover_tests(FoamRenderTests DISCOVERY_TIMEOUT 60)

if(FOAMVTK_BUILD_APPS)
  add_executable(FoamAppTests Cxx/TestFoamApp.cxx)
  target_link_libraries(FoamAppTests PRIVATE FoamVTK::VTK FoamVTK::Core GTest::gtest_main
    foamvtk_warnings)
  target_compile_definitions(FoamAppTests PRIVATE
    FOAM_EXECUTABLE="$<TARGET_FILE:foam>" FOAMVTK_DATA_DIR="${FOAMVTK_DATA_DIR}"
    FOAMVTK_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(FoamAppTests foam)
  get_property(_mpiexec GLOBAL PROPERTY FOAMVTK_MPIEXEC)
  if(_mpiexec)
    target_compile_definitions(FoamAppTests PRIVATE FOAM_MPIEXEC="${_mpiexec}")
  endif()
  gtest_discover_tests(FoamAppTests DISCOVERY_TIMEOUT 60)
endif()

# A sanitizer tree (FOAMVTK_SANITIZE, or the fuzzers' tree, which is instrumented with ASan and
# UBSan too) runs the heaviest tests at a smaller size (FoamTestUtilities.h, Scaled).
if(FOAMVTK_SANITIZE OR FOAMVTK_BUILD_FUZZERS)
  foreach(t FoamCoreTests FoamVTKTests FoamAnalysisTests FoamRenderTests)
    target_compile_definitions(${t} PRIVATE FOAMVTK_SANITIZED=1)
  endforeach()
  if(TARGET FoamAppTests)
    target_compile_definitions(FoamAppTests PRIVATE FOAMVTK_SANITIZED=1)
  endif()
  return() # the install / find_package check runs in the plain tree
endif()

# Another project can find_package(FoamVTK) from an installed tree.
add_test(NAME FoamVTK.InstallAndFindPackage
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/Consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    "-DGENERATOR=${CMAKE_GENERATOR}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/Consumer/RunConsumer.cmake)
set_tests_properties(FoamVTK.InstallAndFindPackage PROPERTIES TIMEOUT 600)
