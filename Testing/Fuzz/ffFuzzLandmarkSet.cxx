// Fuzz target: every single-set landmark format ReadLandmarkSet reads (Slicer .fcsv and .mrk.json, CSV, elastix .pts,
// ANTs-style .txt), and the pairing of two of them. The first byte picks the format.
#include "ffFuzzInput.h"
#include "ffLandmarkFileIO.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path =
    foldfree::fuzzing::WriteInputNamedByFirstByte(data, size, { ".fcsv", ".mrk.json", ".csv", ".pts", ".txt" });
  if (!path.empty())
  {
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadLandmarkSet(path); });
    foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadLandmarkPairs(path, path); });
  }
  return 0;
}
