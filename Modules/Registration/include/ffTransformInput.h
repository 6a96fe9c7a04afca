#pragma once

// What `transform-points --transform` and `jacobian --field` accept besides a displacement field: the kind of a
// transform input and the point mapping through ITK, behind a header without ITK (ffITKTransformInput.h has the
// ITK-typed part). The ITK code is in ffTransformInput.cxx, one translation unit.
#include <Eigen/Core>

#include <string>

namespace foldfree
{

/** What a transform input file holds. */
enum class TransformInputKind
{
  /** FoldFree's own map, `foldfree warp --transform T.json` (ffCompositeMapJSON.h). */
  CompositeMapJSON,
  /** An ITK transform file (.h5/.hdf5, .tfm/.txt, .mat) read by itk::TransformFileReaderTemplate<double>: any ITK
   * transform (affine, BSpline, DisplacementFieldTransform, composite) and FoldoverFreeRBFTransform. */
  ITKTransformFile,
  /** A displacement field image (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr): u(x) = T(x) - x at the voxel centres, LPS
   * mm, applied by itk::DisplacementFieldTransform with linear interpolation. */
  DisplacementField
};

/** The kind of `path`, from its content where that decides (an HDF5 signature, JSON's `{`, ITK's
 * `#Insight Transform File` line) and otherwise from its extension. Throws InputError naming `option` and `path` for a
 * missing or unreadable file, an elastix TransformParameters file (with what to do instead), a .txt/.tfm that is not
 * an ITK transform file, and an extension of none of the kinds (listing them). */
TransformInputKind
DetectTransformInputKind(const std::string & path, const std::string & option);

/** "FoldFree JSON map", "ITK transform file", "displacement field". */
const char *
TransformInputKindName(TransformInputKind kind);

/** The result of MapPointsThroughITKInput. */
struct ITKPointMapping
{
  /** #P by 3 images (or preimages), LPS mm; z = 0 for a 2-D transform. */
  Eigen::MatrixXd Points;
  /** 2 or 3: the transform's. */
  unsigned int Dimension{ 0 };
  /** The transform, as ITK names it ("AffineTransform_double_3_3", "CompositeTransform_double_3_3 of 2: ...") or the
   * field's grid ("displacement field 10 x 12 x 8, spacing ..."). */
  std::string Description;
  /** Points outside the field's grid (beyond half a voxel from the outermost voxel centres), where
   * DisplacementFieldTransform's displacement is 0 (as in ITK and ANTs): only for fields and transforms holding one. */
  Eigen::Index PointsOutsideField{ 0 };
  /** --inverse was computed per point by Newton's method (no closed-form inverse: fields, BSplines, ...). */
  bool NumericalInverse{ false };
};

/** Maps #P by 3 LPS points through an ITK transform file or a displacement field (`kind` is not CompositeMapJSON), or
 * with `inverse` through its inverse: ITK's GetInverseTransform() where the transform has one (affine, composites of
 * invertible transforms), otherwise per point by damped Newton iteration on T(x) = y (finite-difference Jacobian),
 * which must bring |T(x) - y| within `tolerance` mm. Throws InputError naming `option`/`path` (unreadable, not 2-D or
 * 3-D), `pointsPath` (a point off the plane z = 0 of a 2-D transform; points whose inversion did not converge, with
 * their 1-based numbers; a non-finite image). */
ITKPointMapping
MapPointsThroughITKInput(const std::string & path,
                         const std::string & option,
                         TransformInputKind kind,
                         const Eigen::MatrixXd & points,
                         const std::string & pointsPath,
                         bool inverse,
                         double tolerance);

} // namespace foldfree
