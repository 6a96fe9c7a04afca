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
}

} // namespace foldfree
