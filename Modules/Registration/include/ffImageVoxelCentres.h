#ifndef ffImageVoxelCentres_h
#define ffImageVoxelCentres_h

#include "ffPointMatrix.h"

#include "itkImageBase.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace foldfree
{

/** The physical (LPS) centres of the voxels of `image`'s buffered region, one row per voxel in buffer order (row =
 * ITK's offset), the sample points of a warp on that grid. Multi-threaded, one first-axis line at a time:
 * x = origin + Direction diag(spacing) index, as TransformIndexToPhysicalPoint computes it. */
template <unsigned int VDimension>
PointMatrix<VDimension>
ImageVoxelCentres(const itk::ImageBase<VDimension> * image)
{
  const auto region = image->GetBufferedRegion();
  PointMatrix<VDimension> centres(static_cast<Eigen::Index>(region.GetNumberOfPixels()), VDimension);
  const auto direction = image->GetDirection();
  const double firstSpacing = image->GetSpacing()[0];
  const Eigen::Index lineLength = static_cast<Eigen::Index>(region.GetSize(0));
  if (lineLength == 0)
  {
    return centres;
  }
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, centres.rows() / lineLength, 64),
                    [&](const tbb::blocked_range<Eigen::Index> & lines)
                    {
                      itk::Point<double, VDimension> start;
                      for (Eigen::Index line = lines.begin(); line < lines.end(); ++line)
                      {
                        const Eigen::Index first = line * lineLength;
                        image->TransformIndexToPhysicalPoint(image->ComputeIndex(first), start);
                        for (Eigen::Index i = 0; i < lineLength; ++i)
                        {
                          for (unsigned int d = 0; d < VDimension; ++d)
                          {
                            centres(first + i, d) = start[d] + direction(d, 0) * firstSpacing * double(i);
                          }
                        }
                      }
                    });
  return centres;
}

} // namespace foldfree

#endif
