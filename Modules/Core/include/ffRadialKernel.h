#pragma once

#include <cmath>
#include <string>
#include <string_view>

namespace foldfree
{

/** The radial basis functions of the Core engine. */
enum class KernelType
{
  ThinPlateSpline, ///< phi(r) = r^2 log r (the thesis' choice, Sec. 4.2)
  Biharmonic,      ///< phi(r) = r (ITK's 3D thin-plate spline kernel); has a cusp at r = 0
  Gaussian,        ///< phi(r) = exp(-r^2 / sigma^2), sigma = Parameter
  Wendland         ///< phi(r) = (1 - r/a)_+^4 (4 r/a + 1), support a = Parameter (C2, compact)
};

/** "tps", "biharmonic" (also "r"), "gaussian", "wendland"; throws InputError naming the accepted names. */
KernelType
ParseKernelType(std::string_view name);

/** The name ParseKernelType accepts for `type`. */
std::string_view
KernelTypeName(KernelType type);

namespace detail
{
// Each profile evaluates phi and the gradient factor phi'(r)/r from r^2, so that the gradient of
// phi(|x - c|) is factor * (x - c) and the kernels that need no square root do not take one. The factor is
// 0 at r = 0 where phi'(r)/r has no finite limit (TPS, biharmonic); HasCusp marks the kernel whose
// one-sided derivative phi'(0+) is not zero, so callers can bound the gradient there instead.

struct ThinPlateSplineProfile
{
  static constexpr bool HasCusp = false;
  static inline void
  Evaluate(double r2, double /*parameter*/, double & phi, double & factor)
  {
    const bool positive = r2 > 0.0;
    const double logR2 = std::log(positive ? r2 : 1.0);
    phi = 0.5 * r2 * logR2;                // r^2 log r
    factor = positive ? logR2 + 1.0 : 0.0; // (2 r log r + r) / r
  }
};

struct BiharmonicProfile
{
  static constexpr bool HasCusp = true;
  static inline void
  Evaluate(double r2, double /*parameter*/, double & phi, double & factor)
  {
    const double r = std::sqrt(r2);
    phi = r;
    // Divide unconditionally, then select: a division under a condition is not turned into vector code without
    // AVX-512's masks (it might trap), which left the x86-64-v3 and baseline paths scalar.
    const double inverse = 1.0 / (r2 > 0.0 ? r : 1.0);
    factor = r2 > 0.0 ? inverse : 0.0;
  }
};

struct GaussianProfile
{
  static constexpr bool HasCusp = false;
  // parameter is 1 / sigma^2
  static inline void
  Evaluate(double r2, double inverseSigma2, double & phi, double & factor)
  {
    phi = std::exp(-r2 * inverseSigma2);
    factor = -2.0 * inverseSigma2 * phi;
  }
};

struct WendlandProfile
{
  static constexpr bool HasCusp = false;
  // parameter is 1 / a
  static inline void
  Evaluate(double r2, double inverseSupport, double & phi, double & factor)
  {
    const double t = std::sqrt(r2) * inverseSupport;
    const double inside = 1.0 - t; // computed unconditionally, then selected: see BiharmonicProfile
    const double s = t < 1.0 ? inside : 0.0;
    const double s3 = s * s * s;
    phi = s3 * s * (4.0 * t + 1.0);
    factor = -20.0 * inverseSupport * inverseSupport * s3; // d/dr (1-t)^4 (4t+1) = -20 t (1-t)^3 / a
  }
};
} // namespace detail

/** \class RadialKernel
 * \brief A radial basis function phi(r) with its analytic radial derivative (the phi of Eq. 4.2).
 * \ingroup FoldFreeCore
 */
struct RadialKernel
{
  KernelType Type{ KernelType::Biharmonic };
  /** sigma of the Gaussian, support radius a of Wendland C2; ignored by TPS and biharmonic. */
  double Parameter{ 0.0 };

  /** Throws InputError if Parameter is not a finite positive number for Gaussian and Wendland. */
  void
  Validate() const;

  /** phi(r). */
  double
  Value(double r) const;

  /** phi'(r) for r > 0; the one-sided derivative at r = 0. */
  double
  Derivative(double r) const;

  /** One-sided phi'(0+): 1 for the biharmonic kernel's cusp, 0 for the others. */
  double
  DerivativeAtZero() const
  {
    return Type == KernelType::Biharmonic ? 1.0 : 0.0;
  }

  /** sup over r in [a, b] of max(|phi''(r)|, |phi'(r) / r|), 0 <= a <= b: the spectral norm of the Hessian of
   * phi(|x - c|) at distance r, whose eigenvalues are phi'' along x - c and phi'/r across it. It bounds how fast the
   * gradient of one RBF term varies on a ball that stays between distances a and b of its centre (the cell
   * certificate, Documentation/Algorithm.md). +infinity for a = 0 with TPS (log r) and biharmonic (1/r). */
  double
  HessianNormBound(double a, double b) const;

  /** A(r) = phi''(r) - phi'(r)/r for r > 0: the Hessian of phi(|x - c|) is A(r) n n^T + (phi'(r)/r) I with
   * n = (x - c)/r. */
  double
  HessianRadialPart(double r) const;

  /** sup over r in [a, b] of |A'(r)| + 3 |A(r)| / r, 0 <= a <= b: bounds the third derivative tensor of
   * phi(|x - c|) (d/dv of A n n^T + (phi'/r) I, with |d n/dv| <= 1/r and (phi'/r)' = A / r). +infinity for a = 0 with
   * TPS (6/r) and biharmonic (4/r^2). */
  double
  ThirdDerivativeBound(double a, double b) const;

  /** sup over r in [0, b] of |phi'(r)|: the largest gradient of one RBF term within distance b of its centre (the
   * one-sided slopes of the biharmonic cusp included). */
  double
  SlopeBound(double b) const;

  /** The parameter the detail profiles take: 1/sigma^2, 1/a, or 0. */
  double
  ProfileParameter() const;

  /** e.g. "wendland (support 30)". */
  std::string
  Describe() const;
};

/** Calls f(profile) with the detail profile of `kernel`, so hot loops are compiled once per kernel. */
template <typename TFunction>
decltype(auto)
DispatchKernelProfile(const RadialKernel & kernel, TFunction && f)
{
  switch (kernel.Type)
  {
    case KernelType::ThinPlateSpline:
      return f(detail::ThinPlateSplineProfile{});
    case KernelType::Gaussian:
      return f(detail::GaussianProfile{});
    case KernelType::Wendland:
      return f(detail::WendlandProfile{});
    case KernelType::Biharmonic:
    default:
      return f(detail::BiharmonicProfile{});
  }
}

} // namespace foldfree
