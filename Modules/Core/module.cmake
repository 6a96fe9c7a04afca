foldfree_module(Core
  DOCUMENTATION "n-D iterative foldover-free RBF deformation (thesis Ch. 4): radial kernels, the RBF
interpolant with affine part, the rigorous step length, the composite map with its Jacobian, and rerouting of
crossing constraint paths; the landmark files (Slicer .fcsv/.mrk.json, CSV, elastix .pts), the versioned JSON
transform file and the pieces of the report schema. Eigen, TBB and nlohmann-json only: no ITK, no VTK."
  EXTERNAL Eigen3 TBB nlohmann_json)
