# FoamVTK::Render: pictures of foams (PNG with Cairo, SVG as text), headless.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FOAMVTK_CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(FoamRender FoamRender.cxx)
add_library(FoamVTK::Render ALIAS FoamRender)
set_target_properties(FoamRender PROPERTIES EXPORT_NAME Render OUTPUT_NAME foamvtk_render)
target_include_directories(FoamRender PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK>)
target_link_libraries(FoamRender PUBLIC FoamCore PRIVATE FoamVTKLayer PkgConfig::FOAMVTK_CAIRO
  $<BUILD_INTERFACE:foamvtk_warnings>)
install(TARGETS FoamRender EXPORT FoamVTKTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES FoamRender.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/FoamVTK)
