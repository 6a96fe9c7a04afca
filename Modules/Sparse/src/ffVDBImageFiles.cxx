#include "ffVDBImageFiles.h"
#include "ffVDBGridAsImage.h"

#include "ffImageFileIO.h"
#include "ffInputError.h"
#include "ffVDBFile.h"
#include "itkVDBGridConversion.h"

namespace foldfree
{

void
WriteGridAsImage(const openvdb::GridBase & grid, const std::string & stagedPath, const std::string & finalPath)
{
  if (const auto * floats = dynamic_cast<const openvdb::FloatGrid *>(&grid))
  {
    WriteImage(itk::VDBGridToImage<itk::Image<float, 3>>(*floats, finalPath).GetPointer(), stagedPath, finalPath);
  }
  else if (const auto * doubles = dynamic_cast<const openvdb::DoubleGrid *>(&grid))
  {
    WriteImage(itk::VDBGridToImage<itk::Image<double, 3>>(*doubles, finalPath).GetPointer(), stagedPath, finalPath);
  }
  else if (const auto * labels = dynamic_cast<const openvdb::Int32Grid *>(&grid))
  {
    WriteImage(itk::VDBGridToImage<itk::Image<int, 3>>(*labels, finalPath).GetPointer(), stagedPath, finalPath);
  }
  else
  {
    throw InputError(finalPath + ": a " + grid.type() + " grid cannot be written as an image");
  }
}

void
WriteImageAsVDB(const itk::Image<float, 3> * image,
                const std::string & path,
                const std::string & finalPath,
                const std::string & gridName,
                float background)
{
  auto grid = itk::ImageToVDBGrid<openvdb::FloatGrid>(image, background);
  grid->setName(gridName);
  if (grid->activeVoxelCount() == 0)
  {
    throw InputError(finalPath + ": every voxel equals the background " + std::to_string(background) +
                     "; a .vdb of it would be empty");
  }
  WriteVDBGrids(path, { grid });
}

} // namespace foldfree
