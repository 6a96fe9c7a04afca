#pragma once

// Reading pictures the commands wrote back, for the command tests.
#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkRGBPixel.h"

#include <filesystem>
#include <set>

namespace foldfree::testing
{

using RGBPicture = itk::Image<itk::RGBPixel<unsigned char>, 2>;

/** The image at `path`, read as TImage (ITK converts the pixel type). */
template <typename TImage>
typename TImage::Pointer
ReadPicture(const std::filesystem::path & path)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path.string());
  reader->Update();
  return reader->GetOutput();
}

/** Distinct colours of a picture, to tell a drawing from a blank one. */
inline std::size_t
DistinctColours(const RGBPicture * image)
{
  std::set<unsigned int> colours;
  const auto * pixel = image->GetBufferPointer();
  const std::size_t count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t p = 0; p < count; ++p)
  {
    colours.insert(unsigned(pixel[p][0]) << 16 | unsigned(pixel[p][1]) << 8 | unsigned(pixel[p][2]));
  }
  return colours.size();
}

} // namespace foldfree::testing
