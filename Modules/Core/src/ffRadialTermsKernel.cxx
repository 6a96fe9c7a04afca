// The one translation unit with the N * m hot loop. No Eigen here: it is compiled for several instruction
// sets, and Eigen's fixed-size types change alignment with the instruction set, which would break the
// one-definition rule against the rest of the library.
#include "ffRadialTermsKernel.h"
#include "ffInstructionSet.h"

#include <cmath>

// glibc's libmvec holds vector exp and log for every path (_ZGVbN2v_exp, _ZGVdN4v_exp, _ZGVeN8v_exp, ...), but
// <math.h> declares them only under -ffast-math, which this loop must not have (it would drop the NaN and
// signed-zero rules the certificate's bounds rely on). Declared here, the Gaussian and thin-plate loops vectorise
// instead of calling the scalar function once per lane (libmvec's results are within 4 ulp).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
extern "C"
{
  __attribute__((simd("notinbranch"))) double
  exp(double) noexcept;
  __attribute__((simd("notinbranch"))) double
  log(double) noexcept;
}
#endif

// One function per instruction set, chosen per call by ActiveInstructionSet() (not GCC's target_clones, whose
// load-time choice cannot be overridden: each path must be measurable and testable on one machine).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#  define FOLDFREE_HAS_X86_64_LEVELS 1
#  define FOLDFREE_TARGET_V4 __attribute__((target("arch=x86-64-v4")))
#  define FOLDFREE_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#else
#  define FOLDFREE_HAS_X86_64_LEVELS 0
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

// The switch sits in each per-target function itself (through these always-inline helpers): a lambda or any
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

// Each path: the kernel switch and its loops, inlined into a function compiled for that instruction set.
#define FOLDFREE_RADIAL_TERMS_PATH(ATTRIBUTES, SUFFIX)                                                                 \
  ATTRIBUTES void Block2D##SUFFIX(                                                                                     \
    const RadialTermsInput & input, const double(&x)[2][W], double * u, double * g, double * cusp)                     \
  {                                                                                                                    \
    DispatchBlock<2>(input, x, u, g, cusp);                                                                            \
  }                                                                                                                    \
  ATTRIBUTES void Block3D##SUFFIX(                                                                                     \
    const RadialTermsInput & input, const double(&x)[3][W], double * u, double * g, double * cusp)                     \
  {                                                                                                                    \
    DispatchBlock<3>(input, x, u, g, cusp);                                                                            \
  }                                                                                                                    \
  ATTRIBUTES void Point2D##SUFFIX(                                                                                     \
    const RadialTermsInput & input, const double(&x)[2], double * u, double * g, double * cusp)                        \
  {                                                                                                                    \
    DispatchPoint<2>(input, x, u, g, cusp);                                                                            \
  }                                                                                                                    \
  ATTRIBUTES void Point3D##SUFFIX(                                                                                     \
    const RadialTermsInput & input, const double(&x)[3], double * u, double * g, double * cusp)                        \
  {                                                                                                                    \
    DispatchPoint<3>(input, x, u, g, cusp);                                                                            \
  }

FOLDFREE_RADIAL_TERMS_PATH(, Baseline)
#if FOLDFREE_HAS_X86_64_LEVELS
FOLDFREE_RADIAL_TERMS_PATH(FOLDFREE_TARGET_V3, V3)
FOLDFREE_RADIAL_TERMS_PATH(FOLDFREE_TARGET_V4, V4)
#  define FOLDFREE_CALL_PATH(NAME, ...)                                                                                \
    switch (ActiveInstructionSet())                                                                                    \
    {                                                                                                                  \
      case InstructionSet::X86_64_V4:                                                                                  \
        return NAME##V4(__VA_ARGS__);                                                                                  \
      case InstructionSet::X86_64_V3:                                                                                  \
        return NAME##V3(__VA_ARGS__);                                                                                  \
      case InstructionSet::Baseline:                                                                                   \
      default:                                                                                                         \
        return NAME##Baseline(__VA_ARGS__);                                                                            \
    }
#else
#  define FOLDFREE_CALL_PATH(NAME, ...) return NAME##Baseline(__VA_ARGS__);
#endif
} // namespace

void
AccumulateRadialTermsBlock2D(const RadialTermsInput & input,
                             const double (&x)[2][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  FOLDFREE_CALL_PATH(Block2D, input, x, u, gradient, cusp)
}

void
AccumulateRadialTermsBlock3D(const RadialTermsInput & input,
                             const double (&x)[3][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  FOLDFREE_CALL_PATH(Block3D, input, x, u, gradient, cusp)
}

void
AccumulateRadialTermsPoint2D(const RadialTermsInput & input,
                             const double (&x)[2],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  FOLDFREE_CALL_PATH(Point2D, input, x, u, gradient, cusp)
}

void
AccumulateRadialTermsPoint3D(const RadialTermsInput & input,
                             const double (&x)[3],
                             double * u,
                             double * gradient,
                             double * cusp)
{
  FOLDFREE_CALL_PATH(Point3D, input, x, u, gradient, cusp)
}

} // namespace foldfree::detail
