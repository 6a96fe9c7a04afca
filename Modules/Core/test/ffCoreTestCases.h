#pragma once

// Cases shared by the Core tests: regular grids, the randomized landmark sets of the foundation issue
// (60 landmarks uniform in a cube of side 80, displacements uniform in +-10 per axis), and the swap case.

#include "ffPointMatrix.h"
#include "ffRegularGrid.h"
#include "ffRadialKernel.h"

#include <random>
#include <vector>

namespace foldfree::testing
{

/** Regular grid of `perAxis`^VDimension points spanning [low, high] on every axis. */
template <unsigned int VDimension>
PointMatrix<VDimension>
RegularGrid(double low, double high, int perAxis)
{
  return foldfree::RegularGrid<VDimension>(
    VectorType<VDimension>::Constant(low), VectorType<VDimension>::Constant(high), perAxis);
}

template <unsigned int VDimension>
struct LandmarkCase
{
  PointMatrix<VDimension> Source;
  PointMatrix<VDimension> Target;
};

/** `count` landmarks uniform in [0, side]^n, each displaced by a vector uniform in [-10, 10]^n. */
template <unsigned int VDimension>
LandmarkCase<VDimension>
RandomLandmarkCase(std::mt19937 & random, int count = 60, double side = 80.0)
{
  std::uniform_real_distribution<double> position(0.0, side);
  std::uniform_real_distribution<double> displacement(-10.0, 10.0);
  LandmarkCase<VDimension> landmarks;
  landmarks.Source.resize(count, VDimension);
  landmarks.Target.resize(count, VDimension);
  for (int k = 0; k < count; ++k)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      landmarks.Source(k, d) = position(random);
      landmarks.Target(k, d) = landmarks.Source(k, d) + displacement(random);
    }
  }
  return landmarks;
}

/** Two landmarks 20 apart on the x axis swap places while the 2^n corners of [-40, 40]^n hold still (the
 * reference prototype's case; DESIGN.md's peers all fold on it). */
template <unsigned int VDimension>
LandmarkCase<VDimension>
SwapCase()
{
  const int corners = 1 << VDimension;
  LandmarkCase<VDimension> landmarks;
  landmarks.Source.resize(corners + 2, VDimension);
  for (int c = 0; c < corners; ++c)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      landmarks.Source(c, d) = (c >> d) & 1 ? 40.0 : -40.0;
    }
  }
  landmarks.Source.row(corners).setZero();
  landmarks.Source.row(corners + 1).setZero();
  landmarks.Source(corners, 0) = -10.0;
  landmarks.Source(corners + 1, 0) = 10.0;
  landmarks.Target = landmarks.Source;
  landmarks.Target.row(corners).swap(landmarks.Target.row(corners + 1));
  return landmarks;
}

inline std::vector<RadialKernel>
RandomCaseKernels()
{
  // Gaussian sigma and Wendland support are about two and four landmark spacings (80 / 60^(1/3) ~ 20 in 3D).
  return { { KernelType::Biharmonic, 0.0 },
           { KernelType::ThinPlateSpline, 0.0 },
           { KernelType::Gaussian, 20.0 },
           { KernelType::Wendland, 40.0 } };
}

} // namespace foldfree::testing
