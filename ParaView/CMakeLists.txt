# The FoamVTK ParaView plugin: a project of its own, built against ParaView 5.11's own VTK 9.2
# (never the VTK 9.1 of the main tree: one VTK per process). scripts/setup-paraview.sh makes the
# ParaView prefix; scripts/test.sh configures, builds and tests this project with:
#   cmake -S ParaView -B build-paraview -DParaView_DIR=<prefix>/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11
cmake_minimum_required(VERSION 3.16)
project(FoamVTKParaView VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Two-dimensional dry foam in ParaView")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
option(BUILD_SHARED_LIBS "Build shared libraries (the plugin)" ON)

# Only what a server-side plugin needs: no Qt development files. ParaView's VTK::mpi names
# MPI::MPI_C, which a components list does not find by itself.
find_package(MPI REQUIRED COMPONENTS C)
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingServerManager VTKExtensionsCore)
message(STATUS "FoamVTK plugin: ParaView ${ParaView_VERSION} (${ParaView_DIR}), its VTK ${VTK_VERSION}")
find_package(EXPAT REQUIRED)
find_package(ZLIB REQUIRED)

add_library(foamvtk_warnings INTERFACE)
target_compile_options(foamvtk_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

# The VTK-free core and statistics, from the main tree's sources.
set(FOAMVTK_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/..")
# The plugin's solver runs in the ParaView process on one rank: no PETSc back-end there.
set(FOAMVTK_USE_PETSC OFF CACHE BOOL "Build the PETSc back-end when PETSc is found" FORCE)
add_subdirectory("${FOAMVTK_ROOT}/Foam/Core" FoamCore)
add_subdirectory("${FOAMVTK_ROOT}/Analysis/Core" FoamAnalysisCore)

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  ENABLE_BY_DEFAULT ON
  PROVIDES_PLUGINS plugins
  REQUIRES_MODULES required_modules)
foreach(module IN LISTS required_modules)
  if(NOT TARGET "${module}")
    message(FATAL_ERROR "FoamVTK plugin: ParaView lacks the module ${module}")
  endif()
endforeach()
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "FoamVTK.plugins.xml"
  PLUGINS ${plugins})

# Tests with a real ParaView process: pvbatch next to the ParaView this was built against.
enable_testing()
get_filename_component(_pv_prefix "${ParaView_DIR}/../../../.." ABSOLUTE)
find_program(FOAMVTK_PVBATCH pvbatch HINTS "${_pv_prefix}/bin" NO_DEFAULT_PATH)
set(FOAMVTK_FOAM_EXECUTABLE "" CACHE FILEPATH
  "The main tree's foam program: the statistics test compares with foam analyze")
if(FOAMVTK_PVBATCH)
  set(_plugin "${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/paraview-5.11/plugins/FoamVTK/FoamVTK.so")
  set(_tests Coarsening Generator)
  if(FOAMVTK_FOAM_EXECUTABLE)
    list(APPEND _tests Statistics Frames)
  endif()
  foreach(test IN LISTS _tests)
    add_test(NAME ParaView.${test}
      COMMAND "${FOAMVTK_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Testing/Test${test}.py"
        "${_plugin}" "${FOAMVTK_ROOT}/Data" "${FOAMVTK_FOAM_EXECUTABLE}")
    set_tests_properties(ParaView.${test} PROPERTIES TIMEOUT 600)
  endforeach()
  # Rendering: Debian's ParaView draws through GLX only (offscreen rendering aborts), so under a
  # virtual X server (xvfb, which the set-up installs).
  find_program(FOAMVTK_XVFB_RUN xvfb-run)
  if(FOAMVTK_FOAM_EXECUTABLE AND FOAMVTK_XVFB_RUN)
    add_test(NAME ParaView.Rendering
      COMMAND "${FOAMVTK_XVFB_RUN}" -a -s "-screen 0 1024x768x24" "${FOAMVTK_PVBATCH}"
        "${CMAKE_CURRENT_SOURCE_DIR}/Testing/TestRendering.py"
        "${_plugin}" "${FOAMVTK_ROOT}/Data" "${FOAMVTK_FOAM_EXECUTABLE}")
    set_tests_properties(ParaView.Rendering PROPERTIES TIMEOUT 600)
  elseif(FOAMVTK_FOAM_EXECUTABLE)
    message(WARNING "FoamVTK plugin: no xvfb-run: no rendering test")
  endif()
  # The GUI itself, under xvfb-run: its exit code does not tell a failed script, so the script
  # writes a file on success.
  find_program(FOAMVTK_PARAVIEW_GUI paraview HINTS "${_pv_prefix}/bin" NO_DEFAULT_PATH)
  if(FOAMVTK_XVFB_RUN AND FOAMVTK_PARAVIEW_GUI)
    set(_ok "${CMAKE_CURRENT_BINARY_DIR}/gui-test-passed")
    add_test(NAME ParaView.GUI
      COMMAND sh -c "rm -f '${_ok}' && FOAMVTK_PLUGIN='${_plugin}' FOAMVTK_GUI_OK='${_ok}' '${FOAMVTK_XVFB_RUN}' -a -s '-screen 0 1280x1024x24' '${FOAMVTK_PARAVIEW_GUI}' --script='${CMAKE_CURRENT_SOURCE_DIR}/Testing/TestGUI.py' --exit && test -f '${_ok}'")
    set_tests_properties(ParaView.GUI PROPERTIES TIMEOUT 600)
  endif()
else()
  message(WARNING "FoamVTK plugin: no pvbatch under ${_pv_prefix}/bin: no tests")
endif()
