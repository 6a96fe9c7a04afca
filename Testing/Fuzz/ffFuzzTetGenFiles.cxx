// Fuzz target: a TetGen mesh, .node with the .ele of the same name, as ReadTetrahedralMesh reads them (FoldFree's own
// parser: TetGen's loaders never see the files). The input is the .node file, a NUL byte, then the .ele file.
#include "ffFuzzInput.h"
#include "ffTetrahedralMeshIO.h"

#include <algorithm>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::uint8_t * split = std::find(data, data + size, std::uint8_t(0));
  const std::string node = foldfree::fuzzing::WriteInput(data, std::size_t(split - data), ".node");
  const std::uint8_t * ele = split == data + size ? split : split + 1;
  foldfree::fuzzing::WriteInput(ele, std::size_t(data + size - ele), ".ele");
  foldfree::fuzzing::ExpectAnswer([&] { foldfree::ReadTetrahedralMesh(node); });
  return 0;
}
