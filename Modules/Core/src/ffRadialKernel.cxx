#include "ffRadialKernel.h"
#include "ffInputError.h"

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
