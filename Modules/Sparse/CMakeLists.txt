# FoldFreeSparse: see module.cmake. OpenVDB's headers are heavy: only the module's sources (the .vdb file, the sparse
# warp, dense image <-> .vdb file), the sparse part of
# foldfree warp and the tests include them; the
# ITK <-> OpenVDB conversion is a header template (include/itkVDBGridConversion.h).
add_library(FoldFreeSparse src/ffVDBFile.cxx src/ffSparseGridWarp.cxx src/ffVDBImageFiles.cxx)
add_library(FoldFree::Sparse ALIAS FoldFreeSparse)
target_include_directories(FoldFreeSparse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeSparse PUBLIC FoldFree::Core FoldFree::Registration OpenVDB::openvdb)
foldfree_target_defaults(FoldFreeSparse)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
