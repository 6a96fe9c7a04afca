// Fuzz target: the JSON transform file (Documentation/TransformFile.md) as `transform-points` reads it: its
// description first, then the whole map in the dimension it declares.
#include "ffCompositeMapJSON.h"
#include "ffFuzzInput.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path = foldfree::fuzzing::WriteInput(data, size, ".json");
  foldfree::fuzzing::ExpectAnswer(
    [&]
    {
      const auto info = foldfree::ReadCompositeMapInfo(path);
      if (info.Dimension == 2)
      {
        foldfree::ReadCompositeMap<2>(path);
      }
      else
      {
        foldfree::ReadCompositeMap<3>(path);
      }
    });
  return 0;
}
