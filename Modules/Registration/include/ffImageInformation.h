#pragma once

// What an image file holds, from its header, and whether ITK can write an extension: checked before any work, with
// errors naming the option and the file. Needs no ITK header (the reading is in src/ffImageFileIO.cxx).
#include "ffLandmarkFileIO.h"

#include <string>

namespace foldfree
{

/** What an image file holds, read from its header only. */
struct ImageInformation
{
  std::string Path;
  unsigned int Dimension{ 0 };
  /** ITK's IOComponentEnum, as an integer so that this header needs no ITK. */
  int ComponentType{ 0 };
  std::string ComponentTypeName;
  unsigned int Components{ 1 };
  /** An RGB or RGBA image, read as its luminance. */
  bool Colour{ false };
  /** The grid (3-D; a 2-D image has z origin 0, z spacing 1 and an identity third row/column). */
  ImageGeometry Geometry;
};

/** Reads the header of `path`. Throws InputError naming `option` and `path` if the file is missing, has no ITK
 * image IO that can read it, or is not a 2-D or 3-D scalar (or RGB/RGBA) image. */
ImageInformation
ReadImageInformation(const std::string & path, const std::string & option);

/** Throws InputError naming `option` when no ITK image writer takes the extension of `path` (.vdb is left to the
 * OpenVDB writer; "" is skipped): checked before any work, not found by the writer at the end. */
void
CheckImageOutputFormat(const std::string & path, const std::string & option);

} // namespace foldfree
