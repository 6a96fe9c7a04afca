foldfree_module(Core
  DOCUMENTATION "n-D iterative foldover-free RBF deformation (thesis Ch. 4): radial kernels, the RBF
interpolant with affine part, the rigorous step length, the composite map with its Jacobian, and rerouting of
crossing constraint paths. Eigen and TBB only: no ITK, no VTK."
  EXTERNAL Eigen3 TBB)
