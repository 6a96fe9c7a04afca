# An ITK pipeline that warps an MRI onto 3D Slicer landmarks with an installed FoldFree:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<FoldFree prefix> && cmake --build build
#   build/foldfree-itk-landmark-warp moving.nii.gz fixed.fcsv moving.fcsv warped.nii.gz [nearest]
cmake_minimum_required(VERSION 3.18)
project(FoldFreeITKLandmarkWarp LANGUAGES C CXX)
# FoldFree::Registration brings ITK (found by FoldFreeConfig.cmake, which also includes ITK's use file: the image IO
# factories are registered for this directory).
find_package(FoldFree 0.1 REQUIRED COMPONENTS Registration)
add_executable(foldfree-itk-landmark-warp ITKLandmarkWarp.cxx)
target_link_libraries(foldfree-itk-landmark-warp PRIVATE FoldFree::Registration)
