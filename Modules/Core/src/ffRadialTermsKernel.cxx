// The one translation unit with the N * m hot loop. No Eigen here: it is compiled for several instruction
// sets (target_clones), and Eigen's fixed-size types change alignment with the instruction set, which would
// break the one-definition rule against the rest of the library.
#include "ffRadialTermsKernel.h"

#include <cmath>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#  define FOLDFREE_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#  define FOLDFREE_TARGET_CLONES
#endif

namespace foldfree::detail
{
namespace
{
constexpr int W = RadialTermsBlockWidth;
// Below this distance a sample counts as sitting on a biharmonic centre (see ffRBFInterpolant.h).
constexpr double CuspRadius2 = 1e-18;

template <int VDimension, typename TProfile>
inline __attribute__((always_inline)) void
AccumulateBlock(const RadialTermsInput & input, const double (&x)[VDimension][W], double * u, double * g, double * cusp)
{
  constexpr int D = VDimension;
  double uSum[D][W] = {};
  double gSum[D * D][W] = {};
  double cuspSum[D][W] = {};
  const double parameter = input.ProfileParameter;
  for (int j = 0; j < input.NumberOfCentres; ++j)
  {
    double c[D];
    double w[D];
    for (int k = 0; k < D; ++k)
    {
      c[k] = input.Centre[k][j];
      w[k] = input.Weight[k][j];
    }
#pragma omp simd
    for (int s = 0; s < W; ++s)
    {
      double d[D];
      double r2 = 0.0;
      for (int k = 0; k < D; ++k)
      {
        d[k] = x[k][s] - c[k];
        r2 += d[k] * d[k];
      }
      double phi = 0.0;
      double factor = 0.0;
      TProfile::Evaluate(r2, parameter, phi, factor);
      if constexpr (TProfile::HasCusp)
      {
        const bool atCentre = r2 < CuspRadius2;
        factor = atCentre ? 0.0 : factor;
        for (int i = 0; i < D; ++i)
        {
          cuspSum[i][s] += atCentre ? std::abs(w[i]) : 0.0;
        }
      }
      for (int i = 0; i < D; ++i)
      {
        uSum[i][s] += w[i] * phi;
        const double wf = w[i] * factor;
        for (int k = 0; k < D; ++k)
        {
          gSum[i * D + k][s] += wf * d[k];
        }
      }
    }
  }
  for (int s = 0; s < W; ++s)
  {
    for (int i = 0; i < D; ++i)
    {
      u[i * W + s] = uSum[i][s];
      cusp[i * W + s] = cuspSum[i][s];
      for (int k = 0; k < D; ++k)
      {
        g[(i * D + k) * W + s] = gSum[i * D + k][s];
      }
    }
  }
}

template <int VDimension, typename TProfile>
inline __attribute__((always_inline)) void
AccumulatePoint(const RadialTermsInput & input, const double (&x)[VDimension], double * u, double * g, double * cusp)
{
  constexpr int D = VDimension;
  const int count = input.NumberOfCentres;
  const double parameter = input.ProfileParameter;
  double uSum[D] = {};
  double gSum[D * D] = {};
  double cuspSum[D] = {};
#pragma omp simd reduction(+ : uSum[:D], gSum[:D * D], cuspSum[:D])
  for (int j = 0; j < count; ++j)
  {
    double d[D];
    double r2 = 0.0;
    for (int k = 0; k < D; ++k)
    {
      d[k] = x[k] - input.Centre[k][j];
      r2 += d[k] * d[k];
    }
    double phi = 0.0;
    double factor = 0.0;
    TProfile::Evaluate(r2, parameter, phi, factor);
    if constexpr (TProfile::HasCusp)
    {
      const bool atCentre = r2 < CuspRadius2;
      factor = atCentre ? 0.0 : factor;
      for (int i = 0; i < D; ++i)
      {
        cuspSum[i] += atCentre ? std::abs(input.Weight[i][j]) : 0.0;
      }
    }
    for (int i = 0; i < D; ++i)
    {
      const double wi = input.Weight[i][j];
      uSum[i] += wi * phi;
      const double wf = wi * factor;
      for (int k = 0; k < D; ++k)
      {
        gSum[i * D + k] += wf * d[k];
      }
    }
  }
  for (int i = 0; i < D; ++i)
  {
    u[i] = uSum[i];
    cusp[i] = cuspSum[i];
    for (int k = 0; k < D; ++k)
    {
      g[i * D + k] = gSum[i * D + k];
    }
  }
}

// The switch sits in each target_clones function itself (through these always-inline helpers): a lambda or any
// other out-of-line callee would be compiled once for the baseline instruction set, and the hot loop with it.
template <int VDimension>
inline __attribute__((always_inline)) void
DispatchBlock(const RadialTermsInput & input, const double (&x)[VDimension][W], double * u, double * g, double * cusp)
{
  switch (input.Kernel)
  {
    case KernelType::ThinPlateSpline:
      return AccumulateBlock<VDimension, ThinPlateSplineProfile>(input, x, u, g, cusp);
    case KernelType::Gaussian:
      return AccumulateBlock<VDimension, GaussianProfile>(input, x, u, g, cusp);
    case KernelType::Wendland:
      return AccumulateBlock<VDimension, WendlandProfile>(input, x, u, g, cusp);
    case KernelType::Biharmonic:
    default:
      return AccumulateBlock<VDimension, BiharmonicProfile>(input, x, u, g, cusp);
  }
}

template <int VDimension>
inline __attribute__((always_inline)) void
DispatchPoint(const RadialTermsInput & input, const double (&x)[VDimension], double * u, double * g, double * cusp)
{
  switch (input.Kernel)
  {
    case KernelType::ThinPlateSpline:
      return AccumulatePoint<VDimension, ThinPlateSplineProfile>(input, x, u, g, cusp);
    case KernelType::Gaussian:
      return AccumulatePoint<VDimension, GaussianProfile>(input, x, u, g, cusp);
    case KernelType::Wendland:
      return AccumulatePoint<VDimension, WendlandProfile>(input, x, u, g, cusp);
    case KernelType::Biharmonic:
    default:
      return AccumulatePoint<VDimension, BiharmonicProfile>(input, x, u, g, cusp);
  }
}
} // namespace

FOLDFREE_TARGET_CLONES void
AccumulateRadialTermsBlock2D(const RadialTermsInput & input,
                             const double (&x)[2][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  DispatchBlock<2>(input, x, u, gradient, cusp);
}

FOLDFREE_TARGET_CLONES void
AccumulateRadialTermsBlock3D(const RadialTermsInput & input,
                             const double (&x)[3][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  DispatchBlock<3>(input, x, u, gradient, cusp);
}

FOLDFREE_TARGET_CLONES void
AccumulateRadialTermsPoint2D(const RadialTermsInput & input,
                             const double (&x)[2],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  DispatchPoint<2>(input, x, u, gradient, cusp);
}

FOLDFREE_TARGET_CLONES void
AccumulateRadialTermsPoint3D(const RadialTermsInput & input,
                             const double (&x)[3],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  DispatchPoint<3>(input, x, u, gradient, cusp);
}

} // namespace foldfree::detail
