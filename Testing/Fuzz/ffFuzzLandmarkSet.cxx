// Fuzz target: every single-set landmark format ReadLandmarkSet reads (Slicer .fcsv and .mrk.json, CSV, elastix .pts,
// ANTs-style .txt), and the pairing of two of them. The first byte picks the format.
#include "ffFuzzInput.h"
#include "ffLandmarkFileIO.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  static const char * const extensions[] = { ".fcsv", ".mrk.json", ".csv", ".pts", ".txt" };
  const std::string path = foldfree::fuzzing::WriteInput(data + 1, size - 1, extensions[data[0] % 5]);
  foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadLandmarkSet(path); });
  foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadLandmarkPairs(path, path); });
  return 0;
}
