#ifndef itkVDBGridConversion_h
#define itkVDBGridConversion_h

#include "ffInputError.h"
#include "ffVDBFile.h"

#include "itkImage.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace itk
{

/** The index-to-world transform of an OpenVDB grid for `image`: OpenVDB index (i, j, k) is ITK index
 * (i, j, k) of the image's largest possible region, at the same physical point (LPS, mm).
 * \ingroup FoldFreeSparse
 */
template <typename TImage>
openvdb::math::Transform::Ptr
VDBTransformOfImage(const TImage * image)
{
  static_assert(TImage::ImageDimension == 3, "OpenVDB grids are 3-D");
  openvdb::Vec3d origin;
  openvdb::Vec3d spacing;
  openvdb::Mat3d direction;
  for (unsigned int row = 0; row < 3; ++row)
  {
    origin[row] = image->GetOrigin()[row];
    spacing[row] = image->GetSpacing()[row];
    for (unsigned int column = 0; column < 3; ++column)
    {
      direction(row, column) = image->GetDirection()(row, column);
    }
  }
  return foldfree::LinearTransformFromGeometry(origin, spacing, direction);
}

/** A sparse grid of `image`: voxels whose value differs from `background` by more than `tolerance` become active
 * voxels, the others take the background (OpenVDB's copyFromDense semantics). The grid's transform is
 * VDBTransformOfImage(image); `gridClass` marks a fog volume or a narrow-band level set.
 * \ingroup FoldFreeSparse
 */
template <typename TGrid, typename TImage>
typename TGrid::Ptr
ImageToVDBGrid(const TImage * image,
               typename TGrid::ValueType background,
               typename TGrid::ValueType tolerance = typename TGrid::ValueType(0),
               openvdb::GridClass gridClass = openvdb::GRID_UNKNOWN)
{
  foldfree::InitializeOpenVDB();
  auto grid = TGrid::create(background);
  grid->setTransform(VDBTransformOfImage(image));
  grid->setGridClass(gridClass);
  auto accessor = grid->getAccessor();
  const auto region = image->GetBufferedRegion();
  for (ImageRegionConstIteratorWithIndex<TImage> it(image, region); !it.IsAtEnd(); ++it)
  {
    const auto value = static_cast<typename TGrid::ValueType>(it.Get());
    if (std::abs(double(value) - double(background)) > double(tolerance))
    {
      const auto index = it.GetIndex();
      accessor.setValue(openvdb::Coord(int(index[0]), int(index[1]), int(index[2])), value);
    }
  }
  grid->pruneGrid();
  return grid;
}

/** A narrow-band level set of a signed distance image (world units, negative inside, e.g. from
 * SignedMaurerDistanceMapImageFilter with UseImageSpacing on): voxels closer to the surface than `halfWidth` voxels
 * (of the smallest spacing) are active, the others are inactive at +-background by side (OpenVDB's convention,
 * background = halfWidth * voxel size). Throws foldfree::InputError for a non-positive half width.
 * \ingroup FoldFreeSparse
 */
template <typename TGrid, typename TImage>
typename TGrid::Ptr
ImageToVDBLevelSet(const TImage * distance, double halfWidth = 3.0)
{
  if (!(halfWidth > 0.0))
  {
    throw foldfree::InputError("level set half width must be positive (voxels)");
  }
  foldfree::InitializeOpenVDB();
  const auto spacing = distance->GetSpacing();
  const double voxel = *std::min_element(spacing.Begin(), spacing.End());
  const auto background = static_cast<typename TGrid::ValueType>(halfWidth * voxel);
  auto grid = TGrid::create(background);
  grid->setTransform(VDBTransformOfImage(distance));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto accessor = grid->getAccessor();
  for (ImageRegionConstIteratorWithIndex<TImage> it(distance, distance->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto value = static_cast<typename TGrid::ValueType>(it.Get());
    if (std::abs(value) < background)
    {
      const auto index = it.GetIndex();
      accessor.setValue(openvdb::Coord(int(index[0]), int(index[1]), int(index[2])), value);
    }
  }
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

/** A dense ITK image of `grid` over the bounding box of its active voxels (or `region`'s box when given), background
 * where voxels are inactive; its geometry is the grid's transform (index (i, j, k) of the image's region is OpenVDB
 * index (i, j, k)). Throws foldfree::InputError for a non-linear transform or a grid without active voxels.
 * \ingroup FoldFreeSparse
 */
template <typename TImage, typename TGrid>
typename TImage::Pointer
VDBGridToImage(const TGrid & grid, const std::string & context)
{
  openvdb::Vec3d origin;
  openvdb::Vec3d spacing;
  openvdb::Mat3d direction;
  foldfree::GeometryFromLinearTransform(grid.transform(), origin, spacing, direction, context);
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty())
  {
    throw foldfree::InputError(context + ": the grid has no active voxels");
  }
  auto image = TImage::New();
  typename TImage::IndexType start;
  typename TImage::SizeType size;
  typename TImage::PointType imageOrigin;
  typename TImage::SpacingType imageSpacing;
  typename TImage::DirectionType imageDirection;
  for (unsigned int d = 0; d < 3; ++d)
  {
    start[d] = box.min()[d];
    size[d] = static_cast<SizeValueType>(box.dim()[d]);
    imageOrigin[d] = origin[d];
    imageSpacing[d] = spacing[d];
    for (unsigned int c = 0; c < 3; ++c)
    {
      imageDirection(d, c) = direction(d, c);
    }
  }
  image->SetRegions(typename TImage::RegionType(start, size));
  image->SetOrigin(imageOrigin);
  image->SetSpacing(imageSpacing);
  image->SetDirection(imageDirection);
  image->Allocate();
  auto accessor = grid.getConstAccessor();
  for (ImageRegionIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(static_cast<typename TImage::PixelType>(
      accessor.getValue(openvdb::Coord(int(index[0]), int(index[1]), int(index[2])))));
  }
  return image;
}

} // namespace itk

#endif
