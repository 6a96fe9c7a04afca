// Fuzz target: the constraint CSVs of the 2-D commands: `texmap --constraints` (vertex,u,v; ReadTextureConstraints)
// and `deform2d --constraints` (x,y,target_x,target_y; ReadPlanarConstraints). The first byte picks the reader.
#include "ffFuzzInput.h"
#include "ffPlanarConstraintFile.h"
#include "ffTextureFiles.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  const std::string path = foldfree::fuzzing::WriteInput(data + 1, size - 1, ".csv");
  if (data[0] % 2 == 0)
  {
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadTextureConstraints(path); });
  }
  else
  {
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadPlanarConstraints(path); });
  }
  return 0;
}
