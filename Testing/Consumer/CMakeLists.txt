# A project outside FoamVTK that uses the installed package.
cmake_minimum_required(VERSION 3.16)
project(FoamVTKConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(FoamVTK REQUIRED)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer PRIVATE FoamVTK::Render FoamVTK::Analysis FoamVTK::VTK FoamVTK::Core VTK::IOXML)
vtk_module_autoinit(TARGETS consumer MODULES VTK::IOXML VTK::CommonDataModel)
