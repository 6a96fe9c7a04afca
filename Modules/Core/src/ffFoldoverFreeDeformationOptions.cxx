#include "ffFoldoverFreeDeformation.h"
#include "ffInputError.h"

#include <cmath>
#include <sstream>

namespace foldfree
{

void
FoldoverFreeDeformationOptions::Validate() const
{
  Kernel.Validate();
  const auto require = [](bool condition, const char * option, double value, const char * range)
  {
    if (!condition)
    {
      std::ostringstream message;
      message << "option " << option << " = " << value << " is outside " << range;
      throw InputError(message.str());
    }
  };
  require(SafetyFactor > 0.0 && SafetyFactor < 1.0, "safety factor", SafetyFactor, "(0, 1)");
  require(std::isfinite(Tolerance) && Tolerance > 0.0, "tolerance", Tolerance, "(0, inf)");
  require(MaximumIterations >= 1, "maximum iterations", MaximumIterations, "[1, inf)");
  require(CrossingFraction > 0.0 && CrossingFraction < 1.0, "crossing fraction", CrossingFraction, "(0, 1)");
  require(StallStepLength >= 0.0 && StallStepLength < 1.0, "stall step length", StallStepLength, "[0, 1)");
  require(StallIterations >= 1, "stall iterations", StallIterations, "[1, inf)");
  Certificate.Validate();
}

void
CellCertificateOptions::Validate() const
{
  const auto require = [](bool condition, const char * option, double value, const char * range)
  {
    if (!condition)
    {
      std::ostringstream message;
      message << "certificate option " << option << " = " << value << " is outside " << range;
      throw InputError(message.str());
    }
  };
  require(std::isfinite(StencilSpacing) && StencilSpacing >= 0.0, "stencil spacing", StencilSpacing, "[0, inf)");
  require(
    std::isfinite(StencilAnisotropy) && StencilAnisotropy >= 1.0, "stencil anisotropy", StencilAnisotropy, "[1, inf)");
  require(MaximumDistortion > 1.0, "maximum distortion", MaximumDistortion, "(1, inf]");
  require(MaximumStepDistortion > 1.0, "maximum step distortion", MaximumStepDistortion, "(1, inf]");
  require(
    StencilStepFraction > 0.0 && StencilStepFraction <= 1.0, "stencil step fraction", StencilStepFraction, "(0, 1]");
  require(std::isfinite(DomainMargin) && DomainMargin >= 0.0, "domain margin", DomainMargin, "[0, inf)");
  require(InitialCellsPerAxis >= 1 && InitialCellsPerAxis <= 1024,
          "initial cells per axis",
          InitialCellsPerAxis,
          "[1, 1024]");
  require(MaximumDepth <= 30, "maximum depth", MaximumDepth, "[0, 30]");
  if (DomainLower.size() != DomainUpper.size())
  {
    throw InputError("certificate domain: the lower corner has " + std::to_string(DomainLower.size()) +
                     " coordinates, the upper corner " + std::to_string(DomainUpper.size()));
  }
  for (Eigen::Index d = 0; d < DomainLower.size(); ++d)
  {
    if (!std::isfinite(DomainLower(d)) || !std::isfinite(DomainUpper(d)) || !(DomainUpper(d) > DomainLower(d)))
    {
      std::ostringstream message;
      message << "certificate domain: axis " << d + 1 << " runs from " << DomainLower(d) << " to " << DomainUpper(d)
              << "; it must be a finite, non-empty interval";
      throw InputError(message.str());
    }
  }
}

} // namespace foldfree
