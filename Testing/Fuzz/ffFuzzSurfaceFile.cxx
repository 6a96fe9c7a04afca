// Fuzz target: every surface format ReadSurface reads (ffSurfaceIO.h) as the mesh subcommands use it: .off (FoldFree's
// own reader), .obj, .stl, .ply, .vtp (VTK's readers behind FoldFree's checks of the file). The first byte picks the
// extension, the rest is the file.
#include "ffFuzzInput.h"
#include "ffSurfaceIO.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path =
    foldfree::fuzzing::WriteInputNamedByFirstByte(data, size, { ".off", ".obj", ".stl", ".ply", ".vtp" });
  if (!path.empty())
  {
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadSurface(path); });
  }
  return 0;
}
