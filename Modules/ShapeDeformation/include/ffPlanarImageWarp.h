#pragma once

// The ITK part of ShapeDeformation: a 2-D image as the domain of a deformation (a grid, or a binary shape's
// outline, triangulated) and resampled through the deformed mesh by backward mapping (Sec. 5.1).
#include "ffFoldoverFreeShapeDeformation.h"
#include "ffPlanarMeshes.h"

#include "itkImage.h"

#include <string>
#include <vector>

namespace foldfree
{

using PlanarImage = itk::Image<float, 2>;

enum class PlanarInterpolation
{
  Nearest,
  Linear,
  /** Cubic B-spline (ITK's BSplineInterpolateImageFunction, order 3). */
  BSpline,
  /** Windowed sinc, radius 4, Hamming window (ITK's WindowedSincInterpolateImageFunction). */
  WindowedSinc
};

/** Parses nearest, linear, bspline, sinc; throws InputError naming `option`. */
PlanarInterpolation
ParsePlanarInterpolation(const std::string & text, const std::string & option);

/** An image on `like`'s grid whose pixel (i, j) is `input` interpolated at the continuous index sources.row(j * width +
 * i) (x = column, y = row); NaN sources and sources outside the input get `background`. Multi-threaded over rows. */
PlanarImage::Pointer
ResampleAtSources(const PlanarImage * input,
                  const PointMatrix<2> & sources,
                  const PlanarImage * like,
                  PlanarInterpolation interpolation,
                  double background);

/** The boundary polygons of the shape `mask` > 0.5 (ITK's marching squares at 0.5 on the mask padded by one
 * background pixel, so every contour closes; diagonal pixels connect), in pixel coordinates clamped to the pixel
 * centres 0 .. size - 1, thinned to points about `spacing` apart along each contour. Throws InputError naming
 * `context` when the mask has no shape. */
std::vector<PointMatrix<2>>
ShapeBoundaryPolygons(const PlanarImage * mask, double spacing, const std::string & context);

/** The mesh of an image's domain, pixel centres 0 .. size - 1: the grid of square cells of side `step`, or (`shape`)
 * the outline of the mask > 0.5 triangulated by constrained Delaunay refinement to triangles of edges about `step`
 * (Sec. 5.1). Throws InputError naming `context` for an image smaller than 2 x 2 or a mask with no shape. */
PlanarMesh
TriangulatePlanarImage(const PlanarImage * image, bool shape, double step, const std::string & context);

/** `image` deformed by `deformation` (a mesh on its pixel grid): every output pixel takes the value at its backward
 * map (BackwardMapPixels); pixels the deformed mesh does not cover get `background`. Same grid as `image`. */
PlanarImage::Pointer
WarpPlanarImage(const PlanarImage * image,
                const ShapeDeformationResult & deformation,
                PlanarInterpolation interpolation,
                double background);

/** The grey values 0-255 of `image`, its range stretched (for overlay pictures), row by row from the top. */
std::vector<unsigned char>
GreyBytes(const PlanarImage * image);

} // namespace foldfree
