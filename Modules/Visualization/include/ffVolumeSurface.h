#pragma once

#include "ffTriangleSurface.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace foldfree
{

/** \class ScalarVolume
 * \brief A scalar image on a regular grid with ITK's geometry: physical = Origin + Direction diag(Spacing) index
 * (LPS, mm). Values are stored with the first index fastest, as ITK and VTK store them.
 * \ingroup FoldFreeVisualization
 */
struct ScalarVolume
{
  std::array<int, 3> Size{ { 0, 0, 0 } };
  Eigen::Vector3d Origin{ Eigen::Vector3d::Zero() };
  Eigen::Vector3d Spacing{ Eigen::Vector3d::Ones() };
  Eigen::Matrix3d Direction{ Eigen::Matrix3d::Identity() };
  std::vector<float> Values;
};

/** Checks the geometry of `volume`: a non-empty size whose product is the number of values, positive finite spacing,
 * finite origin, a non-singular finite direction. Throws InputError beginning with `context`. */
void
ValidateScalarVolume(const ScalarVolume & volume, const std::string & context);

/** The isosurface `Values == isovalue` (vtkFlyingEdges3D) in physical space, triangles oriented with outward
 * normals pointing towards values below the isovalue (so the region above it is enclosed), whatever the sign of
 * det Direction. The volume is padded by one voxel of the lowest value, so a region that touches the image border is
 * closed there. Throws InputError for an empty or inconsistent volume, or when no surface results. */
TriangleSurface
ExtractIsosurface(const ScalarVolume & volume, double isovalue);

/** The boundary surface of the region whose value equals `label`, in physical space, closed, with outward normals:
 * flying edges at 1/2 on the padded indicator image of the label, which puts every vertex at the middle of an edge
 * leaving the region (where vtkDiscreteFlyingEdges3D puts it) whatever labels surround the region or whether it touches
 * the border. Throws InputError if no voxel has the label. */
TriangleSurface
ExtractLabelSurface(const ScalarVolume & labels, double label);

/** Windowed-sinc smoothing (vtkWindowedSincPolyDataFilter, non-shrinking) with normalized coordinates; boundary
 * vertices stay fixed, feature edges are not treated specially. Keeps the triangles and the arrays; only the vertices
 * move. `passBand` in (0, 2): smaller smooths more. Throws InputError for `iterations` < 0 or `passBand` outside
 * (0, 2). */
TriangleSurface
SmoothSurface(const TriangleSurface & surface, int iterations = 20, double passBand = 0.1);

} // namespace foldfree
