#pragma once

// The ITK-typed part of ffTransformInput.h: reading a transform input as an itk::Transform and sampling it on an
// image grid (foldfree jacobian). Defined and instantiated for 2 and 3 dimensions in ffTransformInput.cxx.
#include "ffTransformInput.h"

#include "itkImage.h"
#include "itkImageBase.h"
#include "itkTransform.h"
#include "itkVector.h"

#include <string>

namespace foldfree
{

/** Registers ITK's transform file formats (HDF5 .h5, text .tfm/.txt, Matlab .mat) with the transform IO factory and
 * FoldoverFreeRBFTransform with the transform factory (itk::RegisterFoldoverFreeTransforms), once. Debian's ITK
 * registers no transform IO for a program built outside ITK; TransformFileReader/Writer need this first. */
void
RegisterTransformFileFormats();

/** What a displacement field file holds, from its header. */
struct DisplacementFieldInformation
{
  unsigned int Dimension{ 0 };
  unsigned int Components{ 0 };
  std::string ComponentTypeName;
};

/** Reads the header of a displacement field and checks that it is a 2-D or 3-D image with one vector component per
 * dimension. NIfTI stores a vector image as 5-D (x, y, z, t = 1, components) with intent "vector"; ITK's reader
 * presents that as a 3-D vector image, and a 2-D field as 3-D with one slice, which is taken as 2-D here. A NIfTI
 * intent NIFTI_INTENT_DISPVECT (1006, RAS vectors that ITK 5.2 reads as a scalar image) is refused. Throws InputError
 * beginning with `option 'path'`. */
DisplacementFieldInformation
ReadDisplacementFieldInformation(const std::string & path, const std::string & option);

/** 2 or 3: the dimension of the transform in `path` (for a JSON map its "dimension", for a field its header, for an
 * ITK file its first transform). Throws InputError naming `option` and `path`. */
unsigned int
TransformInputDimension(const std::string & path, const std::string & option, TransformInputKind kind);

/** The transform in `path` as an itk::Transform: what TransformFileReaderTemplate<double> read (the composite when
 * the file holds one, else its only transform), an itk::DisplacementFieldTransform over the field (linear
 * interpolation; displacement 0 outside the grid), or a FoldoverFreeRBFTransform holding the JSON map. Throws
 * InputError naming `option` and `path` when it cannot be read, holds several transforms outside a composite, or is
 * not VDimension-D. */
template <unsigned int VDimension>
typename itk::Transform<double, VDimension, VDimension>::Pointer
ReadTransformInput(const std::string & path, const std::string & option, TransformInputKind kind);

/** The grid (origin, spacing, direction, size; no pixels) of the image `path`, which must be VDimension-D (trailing
 * axes of length 1 are dropped down to 2-D). Throws InputError naming `option` and `path`. */
template <unsigned int VDimension>
typename itk::ImageBase<VDimension>::Pointer
ReadReferenceGrid(const std::string & path, const std::string & option);

/** 2 or 3: the dimension of the image `path` with trailing axes of length 1 dropped down to 2. */
unsigned int
ReferenceGridDimension(const std::string & path, const std::string & option);

/** A transform sampled on a grid: the displacement field u(x) = T(x) - x at every voxel centre x, and det J of T
 * there, analytic where the transform has a Jacobian (ComputeJacobianWithRespectToPosition: linear transforms,
 * FoldoverFreeRBFTransform, the JSON map by the chain rule, composites of these), else null. */
template <unsigned int VDimension>
struct SampledTransform
{
  using FieldType = itk::Image<itk::Vector<double, VDimension>, VDimension>;
  using DeterminantImageType = itk::Image<double, VDimension>;
  typename FieldType::Pointer Field;
  typename DeterminantImageType::Pointer AnalyticDeterminant;
  /** What was sampled, as in ITKPointMapping::Description. */
  std::string Description;
};

/** Samples the transform input `path` on `grid` (see SampledTransform). Fields and transforms holding one take the
 * field route (AnalyticDeterminant null): DisplacementFieldTransform's own Jacobian is a difference quotient on the
 * field's grid, not the derivative of the interpolated map. Throws InputError naming `option` and `path` when the
 * transform maps a voxel centre to a non-finite point. */
template <unsigned int VDimension>
SampledTransform<VDimension>
SampleTransformInput(const std::string & path,
                     const std::string & option,
                     TransformInputKind kind,
                     const itk::ImageBase<VDimension> * grid);

} // namespace foldfree
