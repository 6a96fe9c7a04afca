#pragma once

// Synthetic ITK volumes of the image tests.
#include "itkImage.h"

#include <array>

namespace foldfree::testing
{

/** An allocated (values unset) 3-D image of size^3 voxels with Colin27's orientation, direction diag(-1, -1, 1): LPS
 * x and y fall along the first two index axes, so nothing that confuses index, RAS and LPS space passes. */
template <typename TImage>
typename TImage::Pointer
FlippedAxesImage(itk::SizeValueType size, const std::array<double, 3> & spacing, const std::array<double, 3> & origin)
{
  static_assert(TImage::ImageDimension == 3, "a 3-D image");
  auto image = TImage::New();
  typename TImage::SizeType extent;
  extent.Fill(size);
  image->SetRegions(extent);
  typename TImage::SpacingType imageSpacing;
  typename TImage::PointType imageOrigin;
  for (unsigned int d = 0; d < 3; ++d)
  {
    imageSpacing[d] = spacing[d];
    imageOrigin[d] = origin[d];
  }
  image->SetSpacing(imageSpacing);
  image->SetOrigin(imageOrigin);
  typename TImage::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = -1.0;
  direction(1, 1) = -1.0;
  image->SetDirection(direction);
  image->Allocate();
  return image;
}

} // namespace foldfree::testing
