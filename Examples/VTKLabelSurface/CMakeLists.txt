# A VTK inspection of one label's isosurface in a (warped) label image, with FoldFree's surface checks:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<FoldFree prefix> && cmake --build build
#   build/foldfree-vtk-label-surface warped-labels.nii.gz LABEL [surface.vtp]
cmake_minimum_required(VERSION 3.18)
project(FoldFreeVTKLabelSurface LANGUAGES C CXX)
find_package(FoldFree 0.1 REQUIRED COMPONENTS Visualization)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage)
add_executable(foldfree-vtk-label-surface VTKLabelSurface.cxx)
target_link_libraries(foldfree-vtk-label-surface PRIVATE FoldFree::Visualization VTK::CommonCore
  VTK::CommonDataModel VTK::IOImage)
