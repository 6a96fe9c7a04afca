foldfree_module(MeshProcessing
  DOCUMENTATION "Well-shaped, well-spaced meshes and skin sliding (thesis Ch. 6): normalized-cut partition of a
deformed mesh pair (Spectra's generalized eigensolver, Boykov-Kolmogorov boundary refinement), tangent-plane and
curvature-flow smoothing, Laplacian-coordinate resampling with the rotation-scale-shear decomposition and detail
transfer; matched patches resampled through a common unit-square embedding (nanoflann point location)."
  DEPENDS Core Visualization Parameterization
  EXTERNAL CHOLMOD Spectra maxflow nanoflann)
