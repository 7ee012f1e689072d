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
  FoamLinearSolverMixed.cxx
  FoamLinearSolverPetsc.cxx
  FoamMemory.cxx
  FoamMesh.cxx
  FoamNewton.cxx
  FoamSaddlePointSystem.cxx
  FoamT1Policy.cxx
  FoamTopology.cxx
  FoamTriangulate.cxx
  FoamValidate.cxx
  FoamVoronoi.cxx)
add_library(FoamVTK::Core ALIAS FoamCore)
# Eigen's simplicial LDL^T, instantiated in FoamLinearSolver.cxx, factorized the same
# 80,000-unknown system in 0.12 or 0.09 s depending on where its inner loop fell (two builds that
# differed in unrelated lines; measured on the warm 10,000-cell frame); with its loops aligned to
# 64 bytes it took 0.09 s in each layout tried.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-falign-loops=64 FOAMVTK_HAVE_ALIGN_LOOPS)
if(FOAMVTK_HAVE_ALIGN_LOOPS)
  set_source_files_properties(FoamLinearSolver.cxx PROPERTIES COMPILE_OPTIONS -falign-loops=64)
endif()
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
# SuiteSparse's AMD (with CHOLMOD) orders Eigen's simplicial LDL^T.
find_library(FOAMVTK_AMD_LIBRARY amd)
if(FOAMVTK_CHOLMOD_INCLUDE AND FOAMVTK_AMD_LIBRARY)
  target_compile_definitions(FoamCore PRIVATE FOAMVTK_HAVE_AMD)
  target_link_libraries(FoamCore PRIVATE ${FOAMVTK_AMD_LIBRARY})
endif()
# Sequential MUMPS goes into a shared library of its own, libfoamvtk_mumps.so, linked with the
# static archives of Debian's libmumps-seq-dev and exporting none of their symbols: the sequential
# library's stub of MPI (MPI_Init, mpi_allreduce_, ...) and its dmumps_c would otherwise clash with
# Open MPI and PETSc's parallel MUMPS in the same process (foam under mpirun, pvbatch).
find_path(FOAMVTK_MUMPS_INCLUDE dmumps_c.h)
find_path(FOAMVTK_MUMPS_SEQ_INCLUDE mpi.h PATH_SUFFIXES mumps_seq NO_DEFAULT_PATH
  PATHS /usr/include /usr/local/include)
foreach(_lib dmumps_seq smumps_seq mumps_common_seq pord_seq mpiseq_seq)
  string(TOUPPER ${_lib} _LIB)
  find_library(FOAMVTK_${_LIB}_ARCHIVE lib${_lib}.a)
endforeach()
find_library(FOAMVTK_MUMPS_ESMUMPS_LIBRARY esmumps)
find_library(FOAMVTK_MUMPS_SCOTCH_LIBRARY scotch)
find_library(FOAMVTK_MUMPS_SCOTCHERR_LIBRARY scotcherr)
find_library(FOAMVTK_MUMPS_LAPACK_LIBRARY lapack)
find_library(FOAMVTK_MUMPS_BLAS_LIBRARY blas)
find_library(FOAMVTK_MUMPS_GFORTRAN_LIBRARY gfortran PATHS /usr/lib/gcc/x86_64-linux-gnu/12)
if(FOAMVTK_MUMPS_INCLUDE AND FOAMVTK_MUMPS_SEQ_INCLUDE AND FOAMVTK_DMUMPS_SEQ_ARCHIVE
    AND FOAMVTK_SMUMPS_SEQ_ARCHIVE
    AND FOAMVTK_MUMPS_COMMON_SEQ_ARCHIVE AND FOAMVTK_PORD_SEQ_ARCHIVE AND FOAMVTK_MPISEQ_SEQ_ARCHIVE
    AND FOAMVTK_MUMPS_ESMUMPS_LIBRARY AND FOAMVTK_MUMPS_SCOTCH_LIBRARY
    AND FOAMVTK_MUMPS_LAPACK_LIBRARY AND FOAMVTK_MUMPS_BLAS_LIBRARY AND FOAMVTK_MUMPS_GFORTRAN_LIBRARY)
  add_library(FoamMumps SHARED FoamLinearSolverMumps.cxx FoamMumpsBlas.cxx)
  add_library(FoamVTK::Mumps ALIAS FoamMumps)
  set_target_properties(FoamMumps PROPERTIES EXPORT_NAME Mumps OUTPUT_NAME foamvtk_mumps)
  target_include_directories(FoamMumps PRIVATE ${FOAMVTK_MUMPS_INCLUDE} ${FOAMVTK_MUMPS_SEQ_INCLUDE})
  target_compile_definitions(FoamMumps PRIVATE FOAMVTK_HAVE_MUMPS)
  target_link_libraries(FoamMumps PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:foamvtk_warnings>
    ${FOAMVTK_DMUMPS_SEQ_ARCHIVE} ${FOAMVTK_SMUMPS_SEQ_ARCHIVE} ${FOAMVTK_MUMPS_COMMON_SEQ_ARCHIVE}
    ${FOAMVTK_PORD_SEQ_ARCHIVE}
    ${FOAMVTK_MPISEQ_SEQ_ARCHIVE} ${FOAMVTK_MUMPS_ESMUMPS_LIBRARY} ${FOAMVTK_MUMPS_SCOTCH_LIBRARY}
    ${FOAMVTK_MUMPS_SCOTCHERR_LIBRARY} ${FOAMVTK_MUMPS_LAPACK_LIBRARY} ${FOAMVTK_MUMPS_BLAS_LIBRARY}
    ${FOAMVTK_MUMPS_GFORTRAN_LIBRARY})
  # MUMPS's single-column products go to the matrix-vector kernels (FoamMumpsBlas.cxx).
  target_link_options(FoamMumps PRIVATE -Wl,--exclude-libs,ALL -Wl,--wrap=dgemm_ -Wl,--wrap=dtrsm_
    -Wl,--wrap=sgemm_ -Wl,--wrap=strsm_)
  target_link_libraries(FoamCore PRIVATE FoamMumps)
  install(TARGETS FoamMumps EXPORT FoamVTKTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  message(STATUS "FoamVTK: using MUMPS (${FOAMVTK_DMUMPS_SEQ_ARCHIVE}, symbols kept inside libfoamvtk_mumps)")
else()
  target_sources(FoamCore PRIVATE FoamLinearSolverMumps.cxx)
endif()
# PETSc (Debian: petsc-dev, with Open MPI): the iterative back-end (--linear-solver iterative).
option(FOAMVTK_USE_PETSC "Build the PETSc back-end when PETSc is found" ON)
if(FOAMVTK_USE_PETSC)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FOAMVTK_PETSC QUIET IMPORTED_TARGET PETSc)
  endif()
endif()
if(FOAMVTK_PETSC_FOUND)
  find_package(MPI QUIET COMPONENTS CXX) # PETSc's headers include mpi.h
endif()
if(FOAMVTK_PETSC_FOUND AND MPI_CXX_FOUND)
  set_source_files_properties(FoamLinearSolverPetsc.cxx PROPERTIES
    COMPILE_DEFINITIONS FOAMVTK_HAVE_PETSC
    INCLUDE_DIRECTORIES "${FOAMVTK_PETSC_INCLUDE_DIRS};${MPI_CXX_INCLUDE_DIRS}")
  # Full paths (not the imported target) so that the exported package needs no pkg-config.
  target_link_libraries(FoamCore PRIVATE ${FOAMVTK_PETSC_LINK_LIBRARIES} ${MPI_mpi_LIBRARY})
  message(STATUS "FoamVTK: using PETSc ${FOAMVTK_PETSC_VERSION}")
endif()
