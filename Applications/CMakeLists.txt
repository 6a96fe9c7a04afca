# The foldfree command. Subcommands live in a library so the tests call them in-process (ANTs' pattern);
# the executable is only the dispatch table in ffMain.cxx.
add_library(FoldFreeApplications STATIC
  src/ffCommand.cxx
  src/ffDemoCommand.cxx
  src/ffVersion.cxx)
target_include_directories(FoldFreeApplications PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeApplications PUBLIC FoldFree::Core PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
# The image subcommands need the Registration module (ITK); without it the command has only `demo`.
if(FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE
    src/ffImageCommandSupport.cxx
    src/ffWarpCommand.cxx
    src/ffTransformPointsCommand.cxx
    src/ffJacobianCommand.cxx)
  # transform-points and jacobian read ITK transform files (.h5, .tfm/.txt, .mat): the ITKIOTransform* components of
  # FoldFree::Registration, registered by UseITK's generated manager.
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::Registration)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_REGISTRATION)
endif()
# isosurface reads images with ITK and hands them to the Visualization module.
if(FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE src/ffIsosurfaceCommand.cxx src/ffWarpSnapshots.cxx
    src/ffQCReportSupport.cxx
    src/ffQCReportPages.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::Visualization)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_VISUALIZATION)
endif()
# warp reads and writes .vdb grids with the Sparse module (OpenVDB); only ffSparseWarp.cxx includes its headers.
if(FOLDFREE_MODULE_Sparse AND FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE src/ffSparseWarp.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::Sparse)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_SPARSE)
endif()
# texmap needs Parameterization and Visualization (mesh files, its PNG).
if(FOLDFREE_MODULE_Parameterization AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE src/ffTexMapCommand.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::Parameterization)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_PARAMETERIZATION)
endif()
# deform2d (and magnify) need ShapeDeformation, Parameterization's mesh helpers, Visualization (mesh files) and ITK.
if(FOLDFREE_MODULE_ShapeDeformation AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE src/ffDeform2DCommand.cxx src/ffMagnifyCommand.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::ShapeDeformationITK)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_SHAPEDEFORMATION)
endif()
# tetwarp needs TetMesh (TetGen, VTK) and ITK for the label image.
if(FOLDFREE_MODULE_TetMesh)
  target_sources(FoldFreeApplications PRIVATE src/ffTetWarpCommand.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::TetMeshITK)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_TETMESH)
endif()
# partition, smooth and skinslide need MeshProcessing and Visualization (mesh files).
if(FOLDFREE_MODULE_MeshProcessing AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  target_sources(FoldFreeApplications PRIVATE src/ffMeshCommandSupport.cxx src/ffPartitionCommand.cxx src/ffSmoothCommand.cxx
    src/ffSkinSlideCommand.cxx)
  target_link_libraries(FoldFreeApplications PUBLIC FoldFree::MeshProcessing)
  target_compile_definitions(FoldFreeApplications PUBLIC FOLDFREE_HAS_MESHPROCESSING)
endif()
string(REPLACE ";" " " foldfreeModuleList "${FOLDFREE_ENABLED_MODULES}")
target_compile_definitions(FoldFreeApplications PRIVATE
  FOLDFREE_VERSION="${PROJECT_VERSION}"
  FOLDFREE_MODULES="${foldfreeModuleList}"
  FOLDFREE_CMAKE_VERSION="${CMAKE_VERSION}"
  FOLDFREE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
foldfree_target_defaults(FoldFreeApplications)

add_executable(foldfree src/ffMain.cxx)
target_link_libraries(foldfree PRIVATE FoldFreeApplications)
foldfree_target_defaults(foldfree)
install(TARGETS foldfree RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
# The command finds its data at ../share/foldfree from itself (ffVersion.cxx DataDirectory): in the build tree a link
# to the checkout's Data, installed a copy (CMake/FoldFreePackaging.cmake).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/Data ${PROJECT_BINARY_DIR}/share/foldfree SYMBOLIC)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
