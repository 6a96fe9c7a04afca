#include "ffCompositeMapParameters.h"

#include "ffInputError.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace foldfree
{
namespace
{
// Stable codes of the file layout, independent of the enum's order.
double
KernelCode(KernelType type)
{
  switch (type)
  {
    case KernelType::ThinPlateSpline:
      return 0.0;
    case KernelType::Biharmonic:
      return 1.0;
    case KernelType::Gaussian:
      return 2.0;
    case KernelType::Wendland:
      return 3.0;
  }
  return -1.0;
}

/** Reads the array front to back; every failure names the element and what it was meant to be. */
class ParameterCursor
{
public:
  ParameterCursor(const double * values, std::size_t size) : m_Values(values), m_Size(size) {}

  double
  Next(const std::string & what)
  {
    if (m_Position >= m_Size)
    {
      Fail(what, "the array ends here (" + std::to_string(m_Size) + " values)");
    }
    const double value = m_Values[m_Position];
    if (!std::isfinite(value))
    {
      Fail(what, "not a finite number");
    }
    ++m_Position;
    return value;
  }

  /** A count whose `width` values per item must still fit the array. */
  std::size_t
  NextCount(const std::string & what, std::size_t width)
  {
    const double value = Next(what);
    const double left = double(m_Size - m_Position);
    if (!(value >= 0.0) || value != std::floor(value) || value * double(width) > left)
    {
      std::ostringstream message;
      message << "a count of " << value << " does not fit the " << (m_Size - m_Position) << " values left";
      Back();
      Fail(what, message.str());
    }
    return static_cast<std::size_t>(value);
  }

  void
  Back()
  {
    --m_Position;
  }

  [[noreturn]] void
  Fail(const std::string & what, const std::string & problem) const
  {
    throw InputError("FixedParameters[" + std::to_string(m_Position) + "] (" + what + "): " + problem);
  }

  std::size_t
  Position() const
  {
    return m_Position;
  }

  std::size_t
  Size() const
  {
    return m_Size;
  }

private:
  const double * m_Values;
  std::size_t m_Size;
  std::size_t m_Position{ 0 };
};
} // namespace

template <unsigned int VDimension>
std::vector<double>
CompositeMapToParameters(const CompositeMap<VDimension> & map, bool inverse, double inverseTolerance)
{
  std::vector<double> out{
    1.0, double(VDimension), inverse ? 1.0 : 0.0, inverseTolerance, double(map.GetNumberOfSteps())
  };
  for (std::size_t k = 0; k < map.GetNumberOfSteps(); ++k)
  {
    const auto & step = map.GetStep(k);
    const auto & interpolant = step.Interpolant;
    const auto & kernel = interpolant.GetKernel();
    const bool parametric = kernel.Type == KernelType::Gaussian || kernel.Type == KernelType::Wendland;
    out.push_back(KernelCode(kernel.Type));
    out.push_back(parametric ? kernel.Parameter : 0.0);
    out.push_back(step.StepLength);
    const auto & centres = interpolant.GetCentres();
    const auto & weights = interpolant.GetWeights();
    out.push_back(double(centres.rows()));
    for (Eigen::Index j = 0; j < centres.rows(); ++j)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        out.push_back(centres(j, d));
      }
    }
    for (Eigen::Index j = 0; j < weights.rows(); ++j)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        out.push_back(weights(j, d));
      }
    }
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      for (unsigned int l = 0; l < VDimension; ++l)
      {
        out.push_back(interpolant.GetAffineMatrix()(i, l));
      }
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      out.push_back(interpolant.GetTranslation()(d));
    }
  }
  const CertificateSummary & certificate = map.GetCertificate();
  const bool certified = certificate.Enabled && certificate.DomainLower.size() == Eigen::Index(VDimension) &&
                         certificate.DomainUpper.size() == Eigen::Index(VDimension);
  out.push_back(certified ? 1.0 : 0.0);
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    out.push_back(certified ? certificate.DomainLower(d) : 0.0);
  }
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    out.push_back(certified ? certificate.DomainUpper(d) : 0.0);
  }
  out.push_back(certified ? certificate.StencilSpacing : 0.0);
  out.push_back(certified && std::isfinite(certificate.MaximumDistortion) ? certificate.MaximumDistortion : -1.0);
  out.push_back(certified ? certificate.SingularValueLower : 0.0);
  out.push_back(certified ? certificate.SingularValueUpper : 0.0);
  return out;
}

template <unsigned int VDimension>
CompositeMap<VDimension>
ParametersToCompositeMap(const double * parameters, std::size_t size, CompositeMapParameterFlags * flags)
{
  ParameterCursor cursor(parameters, size);
  if (cursor.Next("layout version") != 1.0)
  {
    cursor.Back();
    cursor.Fail("layout version", "this build reads version 1 (written by FoldFree)");
  }
  if (cursor.Next("dimension") != double(VDimension))
  {
    cursor.Back();
    cursor.Fail("dimension",
                "expected " + std::to_string(VDimension) + " for a " + std::to_string(VDimension) + "-D transform");
  }
  CompositeMapParameterFlags read;
  const double inverse = cursor.Next("inverse flag");
  if (inverse != 0.0 && inverse != 1.0)
  {
    cursor.Back();
    cursor.Fail("inverse flag", "must be 0 or 1");
  }
  read.Inverse = inverse == 1.0;
  read.InverseTolerance = cursor.Next("inverse tolerance");
  if (!(read.InverseTolerance > 0.0))
  {
    cursor.Back();
    cursor.Fail("inverse tolerance", "must be greater than 0");
  }
  // The smallest step: kernel code, parameter, length, count, affine matrix, translation.
  constexpr std::size_t smallestStep = 4 + VDimension * VDimension + VDimension;
  const std::size_t steps = cursor.NextCount("number of steps", smallestStep);
  CompositeMap<VDimension> map;
  for (std::size_t k = 0; k < steps; ++k)
  {
    const std::string step = "step " + std::to_string(k + 1) + " ";
    const double code = cursor.Next(step + "kernel code");
    RadialKernel kernel;
    if (code == 0.0)
    {
      kernel.Type = KernelType::ThinPlateSpline;
    }
    else if (code == 1.0)
    {
      kernel.Type = KernelType::Biharmonic;
    }
    else if (code == 2.0)
    {
      kernel.Type = KernelType::Gaussian;
    }
    else if (code == 3.0)
    {
      kernel.Type = KernelType::Wendland;
    }
    else
    {
      cursor.Back();
      cursor.Fail(step + "kernel code", "must be 0 (tps), 1 (biharmonic), 2 (gaussian) or 3 (wendland)");
    }
    kernel.Parameter = cursor.Next(step + "kernel parameter");
    if ((kernel.Type == KernelType::Gaussian || kernel.Type == KernelType::Wendland) && !(kernel.Parameter > 0.0))
    {
      cursor.Back();
      cursor.Fail(step + "kernel parameter", "the gaussian's sigma and wendland's support must be greater than 0");
    }
    const double stepLength = cursor.Next(step + "step length");
    if (!(stepLength > 0.0 && stepLength <= 1.0))
    {
      cursor.Back();
      cursor.Fail(step + "step length", "must lie in (0, 1]");
    }
    const std::size_t centreCount = cursor.NextCount(step + "number of centres", 2 * VDimension);
    if (cursor.Size() - cursor.Position() < 2 * VDimension * centreCount + VDimension * VDimension + VDimension)
    {
      cursor.Fail(step + "coefficients", "the array ends before the step's centres, weights and affine part");
    }
    PointMatrix<VDimension> centres(Eigen::Index(centreCount), VDimension);
    PointMatrix<VDimension> weights(Eigen::Index(centreCount), VDimension);
    for (std::size_t j = 0; j < centreCount; ++j)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        centres(Eigen::Index(j), d) = cursor.Next(step + "centre " + std::to_string(j + 1));
      }
    }
    for (std::size_t j = 0; j < centreCount; ++j)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        weights(Eigen::Index(j), d) = cursor.Next(step + "weight " + std::to_string(j + 1));
      }
    }
    SquareMatrixType<VDimension> affine;
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      for (unsigned int l = 0; l < VDimension; ++l)
      {
        affine(i, l) = cursor.Next(step + "affine matrix");
      }
    }
    VectorType<VDimension> translation;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      translation(d) = cursor.Next(step + "translation");
    }
    RBFInterpolant<VDimension> interpolant;
    try
    {
      interpolant.SetCoefficients(kernel, centres, weights, affine, translation);
    }
    catch (const InputError & error)
    {
      cursor.Fail(step + "coefficients", error.what());
    }
    map.AppendStep(std::move(interpolant), stepLength);
  }
  CertificateSummary certificate;
  const double enabled = cursor.Next("certificate flag");
  if (enabled != 0.0 && enabled != 1.0)
  {
    cursor.Back();
    cursor.Fail("certificate flag", "must be 0 or 1");
  }
  Eigen::VectorXd lower(VDimension);
  Eigen::VectorXd upper(VDimension);
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    lower(d) = cursor.Next("certified domain lower corner");
  }
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    upper(d) = cursor.Next("certified domain upper corner");
  }
  const double stencilSpacing = cursor.Next("certified stencil spacing");
  const double distortion = cursor.Next("certified maximum distortion");
  const double singularLower = cursor.Next("certified singular value lower bound");
  const double singularUpper = cursor.Next("certified singular value upper bound");
  if (cursor.Position() != cursor.Size())
  {
    cursor.Fail("end",
                std::to_string(cursor.Size() - cursor.Position()) +
                  " values more than the steps and the certificate take");
  }
  if (enabled == 1.0)
  {
    if (!(lower.array() <= upper.array()).all())
    {
      throw InputError("FixedParameters (certified domain): the lower corner must not exceed the upper corner");
    }
    certificate.Enabled = true;
    certificate.DomainLower = lower;
    certificate.DomainUpper = upper;
    certificate.StencilSpacing = stencilSpacing;
    certificate.MaximumDistortion = distortion < 0.0 ? std::numeric_limits<double>::infinity() : distortion;
    certificate.SingularValueLower = singularLower;
    certificate.SingularValueUpper = singularUpper;
    map.SetCertificate(certificate);
  }
  if (flags)
  {
    *flags = read;
  }
  return map;
}

template std::vector<double>
CompositeMapToParameters<2>(const CompositeMap<2> &, bool, double);
template std::vector<double>
CompositeMapToParameters<3>(const CompositeMap<3> &, bool, double);
template CompositeMap<2>
ParametersToCompositeMap<2>(const double *, std::size_t, CompositeMapParameterFlags *);
template CompositeMap<3>
ParametersToCompositeMap<3>(const double *, std::size_t, CompositeMapParameterFlags *);

} // namespace foldfree
