#pragma once

// The inverse of a FoldFree map as a displacement field on a grid: what `foldfree warp --inverse-displacement-field`
// writes, and what a library user hands to itk::DisplacementFieldTransform as the inverse.
#include "ffCompositeMap.h"
#include "ffImageVoxelCentres.h"

#include "itkImage.h"
#include "itkImageRegionIterator.h"
#include "itkVector.h"

namespace foldfree
{

/** v(y) = T^-1(y) - y at every voxel centre of `grid` (the moving image), LPS mm: the inverse map as a
 * displacement field in ITK's convention. Rows whose inversion did not reach `tolerance` are counted in `failures`. */
template <unsigned int VDimension, typename TGridImage>
typename itk::Image<itk::Vector<float, VDimension>, VDimension>::Pointer
InverseDisplacementField(const CompositeMap<VDimension> & map,
                         const TGridImage * grid,
                         double tolerance,
                         Eigen::Index & failures)
{
  using FieldType = itk::Image<itk::Vector<float, VDimension>, VDimension>;
  const PointMatrix<VDimension> points = ImageVoxelCentres<VDimension>(grid);
  const PointMatrix<VDimension> preimages = map.InverseTransformPoints(points, tolerance, &failures);
  auto field = FieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetBufferedRegion());
  field->Allocate();
  // Buffer order is the rows' order.
  Eigen::Index row = 0;
  for (itk::ImageRegionIterator<FieldType> it(field, field->GetBufferedRegion()); !it.IsAtEnd(); ++it, ++row)
  {
    typename FieldType::PixelType value;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      value[d] = static_cast<float>(preimages(row, d) - points(row, d));
    }
    it.Set(value);
  }
  return field;
}

} // namespace foldfree
