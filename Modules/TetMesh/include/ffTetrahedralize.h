#pragma once

#include "ffTetrahedralMesh.h"

#include <string>
#include <vector>

namespace foldfree
{

/** Which parts of space enclosed by the input surfaces are meshed. */
enum class DomainRule
{
  /** The winding number of the surfaces, as their orientation says: a region is meshed where it is > 0. A shell
   * whose inner wall faces inward leaves its cavity empty; surfaces all facing outward (bone in muscle in skin)
   * give nested material regions. */
  Winding,
  /** Nesting depth, ignoring orientation: depth 1 meshed, depth 2 a cavity, depth 3 meshed, ... */
  EvenOdd,
  /** Everything enclosed by the outermost surface, each nested region its own material. */
  Filled
};

/** Options of Tetrahedralize; the defaults give a quality mesh of moderate size. */
struct TetrahedralizationOptions
{
  /** TetGen -q: maximum radius-edge ratio of the tetrahedra, >= 1.1 (TetGen's own minimum); 0 turns quality
   * refinement off (TetGen -p only: the constrained Delaunay tetrahedralization of the surface points). */
  double RadiusEdgeRatio{ 1.5 };
  /** TetGen -q/: minimum dihedral angle in degrees that refinement aims for (a target, not a guarantee); 0, TetGen's
   * default, leaves slivers (flat tetrahedra with a good radius-edge ratio), whose volume a small relative motion of
   * their corners inverts. Measured on a box of side 80 (maximum volume 100): 15 raises the worst volume /
   * longest-edge^3 from 0.040 to 0.090 of a regular tetrahedron's, for 25 % more tetrahedra. Must lie in [0, 25]. */
  double MinimumDihedralAngle{ 0.0 };
  /** TetGen -a: maximum tetrahedron volume (units of the surface cubed); 0 means no limit. */
  double MaximumVolume{ 0.0 };
  DomainRule Domain{ DomainRule::Winding };
};

/** What Tetrahedralize did. */
struct TetrahedralizationReport
{
  /** The TetGen switches used. */
  std::string Switches;
  /** Connected components of the input surfaces. */
  int InputComponents{ 0 };
  /** Regions TetGen found between the surfaces, and how many were kept as material. */
  int EnclosedRegions{ 0 };
  int MaterialRegions{ 0 };
  double Seconds{ 0.0 };
};

/** Tetrahedralizes the space enclosed by closed triangle surfaces with TetGen (-p, -q, -a, -A), keeping the input
 * triangles as faces of the mesh. The surfaces may be several files or components (nested walls, a bone inside a
 * muscle inside skin); `options.Domain` says which enclosed regions are material. Regions of the result are
 * numbered 1.. in order of nesting depth.
 * Throws InputError naming `source` when a surface is not closed, is non-manifold, has degenerate triangles,
 * intersects itself or another surface (naming a pair of triangles), or when TetGen fails (with TetGen's reason:
 * self-intersection, very small input feature, two very close facets, out of memory, input error) or meshes no
 * material. */
TetrahedralMesh
Tetrahedralize(const std::vector<TriangleSurface> & surfaces,
               const TetrahedralizationOptions & options,
               const std::string & source,
               TetrahedralizationReport * report = nullptr);

/** The surfaces concatenated into one (vertex indices offset); arrays dropped. */
TriangleSurface
MergeSurfaces(const std::vector<TriangleSurface> & surfaces);

} // namespace foldfree
