# FoldFree's Core alone (Eigen and TBB, no ITK, no VTK): read Slicer landmarks, solve, check the map.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<FoldFree prefix> && cmake --build build
#   build/foldfree-core-landmark-solve fixed.fcsv moving.fcsv
cmake_minimum_required(VERSION 3.18)
project(FoldFreeCoreLandmarkSolve LANGUAGES CXX)
find_package(FoldFree 0.1 REQUIRED COMPONENTS Core)
add_executable(foldfree-core-landmark-solve CoreLandmarkSolve.cxx)
target_link_libraries(foldfree-core-landmark-solve PRIVATE FoldFree::Core)
