#pragma once

// ITK image -> foldfree::ScalarVolume (this module's Eigen-only volume), for code that hands an ITK image to marching
// cubes, sampling or slice pictures. Header only: the library itself has no ITK; its users (the commands, the
// precentral test) do.
#include "ffVolumeSurface.h"

#include "itkImage.h"

namespace foldfree
{

/** The buffered region of a 3-D scalar image, with its geometry: Origin is the physical point of the first buffered
 * voxel (the buffer's start index need not be 0). */
template <typename TPixel>
ScalarVolume
ScalarVolumeFromImage(const itk::Image<TPixel, 3> * image)
{
  ScalarVolume volume;
  const auto region = image->GetBufferedRegion();
  for (unsigned int d = 0; d < 3; ++d)
  {
    volume.Size[d] = static_cast<int>(region.GetSize(d));
    volume.Spacing(d) = image->GetSpacing()[d];
    for (unsigned int c = 0; c < 3; ++c)
    {
      volume.Direction(d, c) = image->GetDirection()(d, c);
    }
  }
  typename itk::Image<TPixel, 3>::PointType first;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), first);
  for (unsigned int d = 0; d < 3; ++d)
  {
    volume.Origin(d) = first[d];
  }
  volume.Values.assign(image->GetBufferPointer(), image->GetBufferPointer() + region.GetNumberOfPixels());
  return volume;
}

} // namespace foldfree
