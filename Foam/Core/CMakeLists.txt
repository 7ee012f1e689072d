# The VTK-free core, also built by the ParaView plugin's project (ParaView/CMakeLists.txt), which
# adds this folder as a subdirectory: it finds its own dependencies and needs only the
# foamvtk_warnings target.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# Foam::Core: the VTK-free core (mesh, geometry, generators).
add_library(FoamCore
  FoamCoarsening.cxx
  FoamCoarseningRun.cxx
  FoamEquations.cxx
  FoamEquilibrium.cxx
  FoamEvolver.cxx
  FoamGasExchange.cxx
  FoamGeometry.cxx
  FoamGenerators.cxx
  FoamLevenbergMarquardtSystem.cxx
  FoamLinearSolver.cxx
  FoamLinearSolverCholmod.cxx
  FoamLinearSolverMumps.cxx
  FoamMesh.cxx
  FoamNewton.cxx
  FoamSaddlePointSystem.cxx
  FoamT1Policy.cxx
  FoamTopology.cxx
  FoamTriangulate.cxx
  FoamValidate.cxx
  FoamVoronoi.cxx)
add_library(FoamVTK::Core ALIAS FoamCore)
set_target_properties(FoamCore PROPERTIES EXPORT_NAME Core OUTPUT_NAME foamvtk_core)
target_include_directories(FoamCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK>)
target_link_libraries(FoamCore PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL $<BUILD_INTERFACE:foamvtk_warnings>)
# OpenMP (GCC's libgomp): the Newton solver's assembly and residuals and the coloured
# Gauss-Seidel run in parallel; OMP_NUM_THREADS or the apps' --threads choose how many threads.
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(FoamCore PUBLIC OpenMP::OpenMP_CXX)
# The linear solvers behind FoamLinearSolver.h, each when present (Eigen's simplicial LDL^T is
# always there): SuiteSparse CHOLMOD (Debian: libsuitesparse-dev) for Levenberg-Marquardt's
# normal equations, and sequential MUMPS (Debian: libmumps-seq-dev) for the saddle-point system.
find_path(FOAMVTK_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
find_library(FOAMVTK_CHOLMOD_LIBRARY cholmod)
if(FOAMVTK_CHOLMOD_INCLUDE AND FOAMVTK_CHOLMOD_LIBRARY)
  target_include_directories(FoamCore PRIVATE ${FOAMVTK_CHOLMOD_INCLUDE})
  target_compile_definitions(FoamCore PRIVATE FOAMVTK_HAVE_CHOLMOD)
  target_link_libraries(FoamCore PRIVATE ${FOAMVTK_CHOLMOD_LIBRARY})
  message(STATUS "FoamVTK: using CHOLMOD (${FOAMVTK_CHOLMOD_LIBRARY})")
endif()
find_path(FOAMVTK_MUMPS_INCLUDE dmumps_c.h)
find_path(FOAMVTK_MUMPS_SEQ_INCLUDE mpi.h PATH_SUFFIXES mumps_seq NO_DEFAULT_PATH
  PATHS /usr/include /usr/local/include)
find_library(FOAMVTK_MUMPS_LIBRARY dmumps_seq)
find_library(FOAMVTK_MUMPS_COMMON_LIBRARY mumps_common_seq)
find_library(FOAMVTK_MUMPS_MPISEQ_LIBRARY mpiseq_seq)
if(FOAMVTK_MUMPS_INCLUDE AND FOAMVTK_MUMPS_SEQ_INCLUDE AND FOAMVTK_MUMPS_LIBRARY
    AND FOAMVTK_MUMPS_COMMON_LIBRARY AND FOAMVTK_MUMPS_MPISEQ_LIBRARY)
  target_include_directories(FoamCore PRIVATE ${FOAMVTK_MUMPS_INCLUDE} ${FOAMVTK_MUMPS_SEQ_INCLUDE})
  target_compile_definitions(FoamCore PRIVATE FOAMVTK_HAVE_MUMPS)
  target_link_libraries(FoamCore PRIVATE ${FOAMVTK_MUMPS_LIBRARY}
    ${FOAMVTK_MUMPS_COMMON_LIBRARY} ${FOAMVTK_MUMPS_MPISEQ_LIBRARY})
  message(STATUS "FoamVTK: using MUMPS (${FOAMVTK_MUMPS_LIBRARY})")
endif()

