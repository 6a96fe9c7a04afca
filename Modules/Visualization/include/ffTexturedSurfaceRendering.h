#pragma once

#include "ffTriangleSurface.h"

#include <string>
#include <vector>

namespace foldfree
{

/** \class TextureImage
 * \brief An 8-bit RGB picture for texture mapping: row 0 is the top row of the picture, as in a PNG file; texture
 * coordinate (0, 0) is its bottom-left corner and (1, 1) its top-right corner (the OBJ/OpenGL convention).
 * \ingroup FoldFreeVisualization
 */
struct TextureImage
{
  int Width{ 0 };
  int Height{ 0 };
  /** Width * Height * 3 bytes, row by row from the top. */
  std::vector<unsigned char> RGB;
};

/** A Size x Size checkerboard of Squares x Squares squares, alternating dark grey (40, 40, 40) and light grey
 * (230, 230, 230), square (0, 0) (at texture coordinate (0, 0), the bottom-left corner) dark; no grid line is drawn,
 * so stretch shows as unequal squares. Where Squares does not divide Size, the squares differ by a pixel,
 * symmetrically about the middle. Throws InputError for a Size below 2 or Squares outside 1..Size. */
TextureImage
CheckerboardTexture(int size = 512, int squares = 16);

/** Reads a texture picture (.png, .jpg/.jpeg, .bmp, .tif/.tiff, .pnm) with VTK's readers; grey pictures are spread to
 * RGB, an alpha channel is dropped. Throws InputError naming `path` (missing, unreadable, not 8-bit, empty). */
TextureImage
ReadTextureImage(const std::string & path);

/** \class TexturedRenderingOptions
 * \brief Size of a textured-mesh picture and where the camera looks from.
 * \ingroup FoldFreeVisualization
 */
struct TexturedRenderingOptions
{
  int Width{ 800 };
  int Height{ 800 };
  /** The camera looks at the centre of the bounding box against this direction (from centre + ViewDirection * d);
   * the zero vector means the area-weighted mean normal of the surface (the side a disk-like patch faces). */
  Eigen::Vector3d ViewDirection{ Eigen::Vector3d::Zero() };
  Eigen::Vector3d Background{ 1.0, 1.0, 1.0 };
};

/** Renders `surface` with per-vertex texture coordinates `uv` (#V by 2) and `texture` offscreen (lit, linear texture
 * interpolation) and writes a PNG of Width x Height pixels to `path` (staged). Needs an X display as
 * RenderSurfacesToPNG does. Throws InputError naming `path`: no triangles, uv count not matching the vertices,
 * non-finite coordinates, an empty texture, no display (the message says to run under xvfb-run -a), an unwritable
 * folder. */
void
RenderTexturedSurfaceToPNG(const TriangleSurface & surface,
                           const PointMatrix<2> & uv,
                           const TextureImage & texture,
                           const TexturedRenderingOptions & options,
                           const std::string & path);

} // namespace foldfree
