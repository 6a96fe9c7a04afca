// Fuzz target: the FixedParameters of itk::FoldoverFreeRBFTransform (ffCompositeMapParameters.h), which
// itk::TransformFileReader hands over from any .h5/.tfm/.txt file: the input's bytes as doubles, read as a 3-D map
// (and, when the first double says 2, as a 2-D one); a map that is accepted is evaluated once.
#include "ffCompositeMapParameters.h"
#include "ffFuzzInput.h"

#include <cstring>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  std::vector<double> values(size / sizeof(double));
  if (!values.empty())
  {
    std::memcpy(values.data(), data, values.size() * sizeof(double));
  }
  foldfree::fuzzing::ExpectAnswer(
    [&]
    {
      if (values.size() > 1 && values[1] == 2.0)
      {
        const auto map = foldfree::ParametersToCompositeMap<2>(values.data(), values.size());
        map.TransformPoint(foldfree::VectorType<2>(0.5, -0.25));
      }
      else
      {
        const auto map = foldfree::ParametersToCompositeMap<3>(values.data(), values.size());
        map.TransformPoint(foldfree::VectorType<3>(0.5, -0.25, 1.0));
      }
    });
  return 0;
}
