foldfree_module(Sparse
  DOCUMENTATION "OpenVDB 10 sparse volumes: .vdb files, ITK images <-> OpenVDB grids with the index-to-world transform
kept equal to ITK's physical LPS geometry, and foldover-free warping of sparse grids at a cost proportional to
their active voxels."
  DEPENDS Core Registration
  EXTERNAL OpenVDB ITK)
