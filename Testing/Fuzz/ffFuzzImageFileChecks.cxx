// Fuzz target: the checks of image files' bytes against their headers (ffImageFileChecks.h), run before ITK's readers
// see a file and after its writers are done: NIfTI-1/-2 (.nii, .nii.gz), PNG, MetaImage (.mha, .mhd). The first byte
// picks the name the file is given, the rest is the file.
#include "ffFuzzInput.h"
#include "ffImageFileChecks.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path =
    foldfree::fuzzing::WriteInputNamedByFirstByte(data, size, { ".nii", ".nii.gz", ".png", ".mha", ".mhd" });
  if (!path.empty())
  {
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::CheckImageDataComplete(path, "--input"); });
  }
  return 0;
}
