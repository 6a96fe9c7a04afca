#pragma once

#include "ffRadialKernel.h"

namespace foldfree::detail
{

/** Samples per call of the radial-term kernels: the loop over centres runs outside, the loop over these
 * samples inside, so each centre is loaded once and the samples fill the SIMD lanes. */
constexpr int RadialTermsBlockWidth = 8;

/** Centres and weights of one RBF as one contiguous array per coordinate (structure of arrays). */
struct RadialTermsInput
{
  KernelType Kernel{ KernelType::Biharmonic };
  double ProfileParameter{ 0.0 };
  int NumberOfCentres{ 0 };
  const double * Centre[3]{};
  const double * Weight[3]{};
};

/** The hot loop of Eq. 4.6/4.7 for one block of RadialTermsBlockWidth samples: over centres j,
 * u_i += lambda_ji phi(r_j), g_ik += lambda_ji phi'(r_j)/r_j (x_k - c_jk), and at a biharmonic centre (see
 * RBFInterpolant::EvaluateWithGradient) cusp_i += |lambda_ji| instead of the gradient term.
 * x[d][s] holds coordinate d of sample s (all RadialTermsBlockWidth lanes are computed; pad unused ones).
 * Outputs, overwritten: u[i * W + s], gradient[(i * D + k) * W + s], cusp[i * W + s] with W the block width.
 * Compiled for several instruction sets, one chosen per call by ActiveInstructionSet() (ffInstructionSet.h), in a
 * translation unit that includes no Eigen, so no Eigen type changes layout between units. */
void
AccumulateRadialTermsBlock2D(const RadialTermsInput & input,
                             const double (&x)[2][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp);

void
AccumulateRadialTermsBlock3D(const RadialTermsInput & input,
                             const double (&x)[3][RadialTermsBlockWidth],
                             double * u,
                             double * gradient,
                             double * cusp);

/** The same sums for one sample, vectorised over the centres instead (for single-point evaluation, e.g.
 * ITK's TransformPoint): x[d] coordinates, u[i], gradient[i * D + k], cusp[i] overwritten. */
void
AccumulateRadialTermsPoint2D(const RadialTermsInput & input,
                             const double (&x)[2],
                             double * u,
                             double * gradient,
                             double * cusp);

void
AccumulateRadialTermsPoint3D(const RadialTermsInput & input,
                             const double (&x)[3],
                             double * u,
                             double * gradient,
                             double * cusp);

} // namespace foldfree::detail
