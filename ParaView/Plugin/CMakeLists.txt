paraview_add_plugin(FoamVTK
  REQUIRED_ON_SERVER
  XML_DOCUMENTATION OFF # the documentation of the proxies needs Qt's help tools at configure time
  VERSION "${PROJECT_VERSION}"
  MODULES FoamVTK::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module")
