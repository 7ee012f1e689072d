cmake_minimum_required(VERSION 3.16)
project(FoamVTK VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Simulation and analysis of two-dimensional dry foam")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FOAMVTK_BUILD_TESTING "Build the FoamVTK tests" ON)
option(FOAMVTK_BUILD_APPS "Build the foam command-line program" ON)
set(FOAMVTK_SANITIZE "" CACHE STRING
  "Sanitizers for every target of the project, e.g. address,undefined (a tree of its own)")
if(FOAMVTK_SANITIZE)
  add_compile_options(-fsanitize=${FOAMVTK_SANITIZE} -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FOAMVTK_SANITIZE})
endif()
option(FOAMVTK_BUILD_FUZZERS
  "Build the libFuzzer targets (clang; every target instrumented with ASan, UBSan and coverage)"
  OFF)
if(FOAMVTK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FOAMVTK_BUILD_FUZZERS needs clang++ (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Dependencies: Debian 12 packages (see README.md).
find_package(EXPAT REQUIRED) # the .vtp check before VTK parses a file (FoamXMLCheck.h)
find_package(ZLIB REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel FiltersCore IOXML IOXMLParser)
if(FOAMVTK_BUILD_APPS)
  find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
endif()

# Warnings for our own targets only.
add_library(foamvtk_warnings INTERFACE)
target_compile_options(foamvtk_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wshadow>)

add_subdirectory(Foam)
add_subdirectory(Analysis)
add_subdirectory(Render)
if(FOAMVTK_BUILD_APPS)
  add_subdirectory(Apps)
endif()

if(FOAMVTK_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(Testing/Fuzz)
endif()

if(FOAMVTK_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(Testing)
endif()

# Exported package: find_package(FoamVTK) gives FoamVTK::Core and FoamVTK::VTK.
install(EXPORT FoamVTKTargets
  NAMESPACE FoamVTK::
  FILE FoamVTKTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/FoamVTK)
configure_package_config_file(cmake/FoamVTKConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/FoamVTKConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/FoamVTK)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/FoamVTKConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/FoamVTKConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/FoamVTKConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/FoamVTK)
