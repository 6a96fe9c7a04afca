// Fuzz target: the landmark pair CSV (fixed_x..moving_z[,label]) of the Core, as `warp --landmarks`, `demo` and
// `tetwarp` read it.
#include "ffFuzzInput.h"
#include "ffLandmarkPairTable.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path = foldfree::fuzzing::WriteInput(data, size, ".csv");
  foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadLandmarkPairTable(path); });
  return 0;
}
