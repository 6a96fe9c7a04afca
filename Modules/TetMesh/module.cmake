foldfree_module(TetMesh
  DOCUMENTATION "Tetrahedral meshes: TetGen tetrahedralization of closed (nested) surfaces and label regions, .vtu and
TetGen .node/.ele files, foldover-free landmark deformation of the mesh vertices with the per-tetrahedron check (no
signed volume may become non-positive), the one-shot RBF comparison, and itk::FoldoverFreeLandmarkWarpMeshFilter on
itk::Mesh."
  DEPENDS Core Registration Visualization
  EXTERNAL TetGen VTK ITK
  COMPONENTS_ITK
    ITKCommon
    ITKMesh
  COMPONENTS_VTK
    CommonCore
    CommonDataModel
    IOXML)
