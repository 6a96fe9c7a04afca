foldfree_module(Parameterization
  DOCUMENTATION "Constrained texture mapping (thesis Ch. 3): convex embeddings of disk-like triangle meshes (interior
holes filled virtually), foldover-free RBF re-parameterization with interior positional constraints and a free
boundary (the Core engine with N = 2, the per-triangle signed-area check, Steiner-vertex subdivision where the step
stalls), Sander et al.'s stretch metrics, and the one-shot TPS and constrained harmonic baselines."
  DEPENDS Core
  EXTERNAL CHOLMOD)
