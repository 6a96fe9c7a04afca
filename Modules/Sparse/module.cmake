foldfree_module(Sparse
  DOCUMENTATION "OpenVDB 10 sparse volumes: .vdb files, ITK images <-> OpenVDB grids with the index-to-world transform
kept equal to ITK's physical LPS geometry. (Warping sparse grids is the open part of its issue.)"
  DEPENDS Core Registration
  EXTERNAL OpenVDB ITK)
