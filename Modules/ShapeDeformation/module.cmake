foldfree_module(ShapeDeformation
  DOCUMENTATION "Topology-preserving 2-D shape and image deformation (thesis Ch. 5): the local/global scheme with
positive-Jacobian bounds in the local step (alpha scaling, Eq. 5.3, or rotation and stretch bounds of the polar
decomposition, Eq. 5.4), a discrete Hodge decomposition that makes the gradient fields integrable (Eq. 5.7-5.9), the
reconstruction of Eq. 5.10 without positional constraints, and the ARAP and eigenvalue-clamping baselines."
  DEPENDS Core Parameterization
  EXTERNAL CHOLMOD CGAL)
