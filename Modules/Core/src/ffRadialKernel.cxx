#include "ffRadialKernel.h"
#include "ffInputError.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace foldfree
{

KernelType
ParseKernelType(std::string_view name)
{
  if (name == "tps" || name == "thin-plate-spline")
  {
    return KernelType::ThinPlateSpline;
  }
  if (name == "biharmonic" || name == "r")
  {
    return KernelType::Biharmonic;
  }
  if (name == "gaussian")
  {
    return KernelType::Gaussian;
  }
  if (name == "wendland")
  {
    return KernelType::Wendland;
  }
  throw InputError("unknown kernel '" + std::string(name) +
                   "': expected one of tps (r^2 log r), biharmonic (r), gaussian, wendland");
}

std::string_view
KernelTypeName(KernelType type)
{
  switch (type)
  {
    case KernelType::ThinPlateSpline:
      return "tps";
    case KernelType::Biharmonic:
      return "biharmonic";
    case KernelType::Gaussian:
      return "gaussian";
    case KernelType::Wendland:
      return "wendland";
  }
  return "biharmonic";
}

void
RadialKernel::Validate() const
{
  if (Type == KernelType::Gaussian || Type == KernelType::Wendland)
  {
    if (!std::isfinite(Parameter) || Parameter <= 0.0)
    {
      std::ostringstream message;
      message << "kernel " << KernelTypeName(Type) << ": " << (Type == KernelType::Gaussian ? "sigma" : "support")
              << " must be a finite positive length, got " << Parameter;
      throw InputError(message.str());
    }
  }
}

double
RadialKernel::ProfileParameter() const
{
  switch (Type)
  {
    case KernelType::Gaussian:
      return 1.0 / (Parameter * Parameter);
    case KernelType::Wendland:
      return 1.0 / Parameter;
    default:
      return 0.0;
  }
}

double
RadialKernel::Value(double r) const
{
  return DispatchKernelProfile(*this,
                               [&](auto profile)
                               {
                                 double phi = 0.0;
                                 double factor = 0.0;
                                 profile.Evaluate(r * r, ProfileParameter(), phi, factor);
                                 return phi;
                               });
}

double
RadialKernel::Derivative(double r) const
{
  if (r <= 0.0)
  {
    return DerivativeAtZero();
  }
  return DispatchKernelProfile(*this,
                               [&](auto profile)
                               {
                                 double phi = 0.0;
                                 double factor = 0.0;
                                 profile.Evaluate(r * r, ProfileParameter(), phi, factor);
                                 return factor * r;
                               });
}

double
RadialKernel::HessianNormBound(double a, double b) const
{
  a = std::max(a, 0.0);
  b = std::max(a, b);
  const double infinity = std::numeric_limits<double>::infinity();
  switch (Type)
  {
    case KernelType::Biharmonic:
      // phi'' = 0, phi'/r = 1/r, decreasing.
      return a > 0.0 ? 1.0 / a : infinity;
    case KernelType::ThinPlateSpline:
    {
      // phi'/r = 2 log r + 1 and phi'' = 2 log r + 3 are monotone in r: their moduli peak at an end.
      if (!(a > 0.0))
      {
        return infinity;
      }
      const double la = 2.0 * std::log(a);
      const double lb = 2.0 * std::log(b);
      return std::max({ std::abs(la + 1.0), std::abs(la + 3.0), std::abs(lb + 1.0), std::abs(lb + 3.0) });
    }
    case KernelType::Gaussian:
    {
      // With p = 1/sigma^2 and t = p r^2: |phi'/r| = 2p e^-t (largest at a), |phi''| = 2p |1 - 2t| e^-t, whose
      // modulus has its interior maximum at t = 3/2.
      const double p = ProfileParameter();
      const double ta = p * a * a;
      const double tb = p * b * b;
      const auto hessian = [](double t) { return std::abs(1.0 - 2.0 * t) * std::exp(-t); };
      double largest = std::max({ std::exp(-ta), hessian(ta), hessian(tb) });
      if (ta <= 1.5 && 1.5 <= tb)
      {
        largest = std::max(largest, hessian(1.5));
      }
      return 2.0 * p * largest;
    }
    case KernelType::Wendland:
    {
      // With p = 1/support and t = p r < 1: |phi'/r| = 20 p^2 (1 - t)^3 (largest at a), |phi''| = 20 p^2 (1 - t)^2
      // |1 - 4t|, whose modulus has its interior maximum at t = 1/2; both vanish for t >= 1.
      const double p = ProfileParameter();
      const double ta = std::min(p * a, 1.0);
      const double tb = std::min(p * b, 1.0);
      const auto hessian = [](double t) { return (1.0 - t) * (1.0 - t) * std::abs(1.0 - 4.0 * t); };
      double largest = std::max({ std::pow(1.0 - ta, 3), hessian(ta), hessian(tb) });
      if (ta <= 0.5 && 0.5 <= tb)
      {
        largest = std::max(largest, hessian(0.5));
      }
      return 20.0 * p * p * largest;
    }
  }
  return infinity;
}

double
RadialKernel::HessianRadialPart(double r) const
{
  switch (Type)
  {
    case KernelType::Biharmonic:
      return -1.0 / r;
    case KernelType::ThinPlateSpline:
      return 2.0;
    case KernelType::Gaussian:
    {
      const double p = ProfileParameter();
      return 4.0 * p * p * r * r * std::exp(-p * r * r);
    }
    case KernelType::Wendland:
    {
      const double p = ProfileParameter();
      const double t = p * r;
      return t < 1.0 ? 60.0 * p * p * t * (1.0 - t) * (1.0 - t) : 0.0;
    }
  }
  return 0.0;
}

double
RadialKernel::ThirdDerivativeBound(double a, double b) const
{
  a = std::max(a, 0.0);
  b = std::max(a, b);
  const double infinity = std::numeric_limits<double>::infinity();
  switch (Type)
  {
    case KernelType::Biharmonic:
      // A = -1/r: |A'| + 3|A|/r = 4/r^2.
      return a > 0.0 ? 4.0 / (a * a) : infinity;
    case KernelType::ThinPlateSpline:
      // A = 2: 6/r.
      return a > 0.0 ? 6.0 / a : infinity;
    case KernelType::Gaussian:
    {
      // A = 4p^2 r^2 e^-t with t = p r^2: |A'| + 3|A|/r = p^2 r e^-t (8 |1 - t| + 12); r e^-t peaks at r^2 = 1/(2p).
      const double p = ProfileParameter();
      const double peak = std::clamp(1.0 / std::sqrt(2.0 * p), a, b);
      const double envelope = peak * std::exp(-p * peak * peak);
      const double linear = std::max(std::abs(1.0 - p * a * a), std::abs(1.0 - p * b * b));
      return p * p * envelope * (8.0 * linear + 12.0);
    }
    case KernelType::Wendland:
    {
      // A = 60 p^2 t (1 - t)^2: |A'| + 3|A|/r = 60 p^3 (1 - t) (|1 - 3t| + 3 (1 - t)), decreasing on [0, 1].
      const double p = ProfileParameter();
      const double t = std::min(p * a, 1.0);
      return 60.0 * p * p * p * (1.0 - t) * (std::abs(1.0 - 3.0 * t) + 3.0 * (1.0 - t));
    }
  }
  return infinity;
}

double
RadialKernel::SlopeBound(double b) const
{
  b = std::max(b, 0.0);
  switch (Type)
  {
    case KernelType::Biharmonic:
      return 1.0;
    case KernelType::ThinPlateSpline:
    {
      // phi'(r) = r (2 log r + 1): |phi'| rises to 2 e^-3/2 at r = e^-3/2, falls to 0 at e^-1/2, then rises again.
      const auto slope = [](double r) { return r > 0.0 ? std::abs(r * (2.0 * std::log(r) + 1.0)) : 0.0; };
      const double dip = std::exp(-1.5);
      return std::max(slope(std::min(b, dip)), slope(b));
    }
    case KernelType::Gaussian:
    {
      // |phi'| = 2 p r e^(-p r^2) peaks at r = 1/sqrt(2p).
      const double p = ProfileParameter();
      const double peak = 1.0 / std::sqrt(2.0 * p);
      const double r = std::min(b, peak);
      return 2.0 * p * r * std::exp(-p * r * r);
    }
    case KernelType::Wendland:
    {
      // |phi'| = 20 p t (1 - t)^3 peaks at t = 1/4.
      const double p = ProfileParameter();
      const double t = std::min(p * b, 0.25);
      return 20.0 * p * t * std::pow(1.0 - t, 3);
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::string
RadialKernel::Describe() const
{
  std::ostringstream text;
  text << KernelTypeName(Type);
  if (Type == KernelType::Gaussian)
  {
    text << " (sigma " << Parameter << ")";
  }
  else if (Type == KernelType::Wendland)
  {
    text << " (support " << Parameter << ")";
  }
  return text.str();
}

} // namespace foldfree
