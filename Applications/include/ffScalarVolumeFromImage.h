#pragma once

// ITK image -> foldfree::ScalarVolume (the Visualization module's Eigen-only volume), for the commands that hand an
// image they read with ITK to marching cubes, sampling or slice pictures.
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
