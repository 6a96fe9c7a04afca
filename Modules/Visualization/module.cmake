foldfree_module(Visualization
  DOCUMENTATION "VTK surfaces: triangle-surface files (.off .stl .ply .obj .vtp), isosurfaces and label-region
surfaces of volumes in physical LPS space (flying edges), and the checks that make a fold visible as numbers:
connected components, Euler characteristic, boundary and non-manifold edges, orientation, self-intersecting
triangle pairs and intersections between surfaces; offscreen PNG pictures of surfaces coloured by a scalar (det J)
and PNG slices of volumes with an overlay and landmarks; the self-contained HTML quality-control page of a run
(--qc-report)."
  DEPENDS Core
  EXTERNAL VTK
  COMPONENTS_VTK
    CommonCore
    CommonDataModel
    CommonExecutionModel
    FiltersCore
    FiltersGeneral
    ImagingCore
    IOCore
    IOGeometry
    IOImage
    IOPLY
    IOXML
    RenderingAnnotation
    RenderingCore
    RenderingFreeType
    RenderingOpenGL2)
