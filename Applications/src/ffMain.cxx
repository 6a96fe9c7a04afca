// The foldfree command: only the dispatch table. Each subcommand is a function in its own source file.
#include "ffCommand.h"
#include "ffDemoCommand.h"
#include "ffInputError.h"
#include "ffInstructionSet.h"
#include "ffTemporaryFiles.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_REGISTRATION
#  include "ffJacobianCommand.h"
#  include "ffTransformPointsCommand.h"
#  include "ffWarpCommand.h"
#endif
#ifdef FOLDFREE_HAS_TETMESH
#  include "ffTetWarpCommand.h"
#endif
#ifdef FOLDFREE_HAS_PARAMETERIZATION
#  include "ffTexMapCommand.h"
#endif
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffIsosurfaceCommand.h"
#endif
#ifdef FOLDFREE_HAS_MESHPROCESSING
#  include "ffMeshProcessingCommands.h"
#endif
#ifdef FOLDFREE_HAS_SHAPEDEFORMATION
#  include "ffDeform2DCommand.h"
#  include "ffMagnifyCommand.h"
#endif

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
struct Subcommand
{
  const char * Name;
  foldfree::CommandFunction Function;
  const char * Summary;
};

constexpr Subcommand Subcommands[] = {
#ifdef FOLDFREE_HAS_REGISTRATION
  { "warp", foldfree::RunWarpCommand, "warp an image onto landmarks without folding (det J > 0 at every voxel)" },
  { "transform-points", foldfree::RunTransformPointsCommand, "map points through a saved transform or its inverse" },
  { "jacobian", foldfree::RunJacobianCommand, "det J, folded voxels and SDlogJ of any displacement field" },
#endif
#ifdef FOLDFREE_HAS_VISUALIZATION
  { "isosurface",
    foldfree::RunIsosurfaceCommand,
    "surface of a label or threshold, its topology and self-intersections" },
#endif
#ifdef FOLDFREE_HAS_PARAMETERIZATION
  { "texmap", foldfree::RunTexMapCommand, "texture-map a disk-like mesh onto constraints without a flipped triangle" },
#endif
#ifdef FOLDFREE_HAS_SHAPEDEFORMATION
  { "deform2d", foldfree::RunDeform2DCommand, "deform a 2-D image, mesh or shape onto constraints without a flip" },
  { "magnify",
    foldfree::RunMagnifyCommand,
    "enlarge a region of an image or video in place, blended by Poisson cloning" },
#endif
#ifdef FOLDFREE_HAS_MESHPROCESSING
  { "partition",
    foldfree::RunPartitionCommand,
    "stretch / compression regions of a deformed mesh pair (normalized cut)" },
  { "smooth", foldfree::RunSmoothCommand, "tangent-plane smoothing or curvature flow of a mesh, with its quality" },
  { "skinslide", foldfree::RunSkinSlideCommand, "skin sliding: reshape the skinny triangles of a deformed mesh" },
#endif
#ifdef FOLDFREE_HAS_TETMESH
  { "tetwarp", foldfree::RunTetWarpCommand, "tetrahedralize (TetGen) and deform a tet mesh without inverting a tet" },
#endif
  { "demo", foldfree::RunDemoCommand, "deform a regular grid with a landmark set and report det J (Core demo)" },
};

void
PrintUsage(std::ostream & out)
{
  out << "foldfree " << foldfree::VersionString() << ": foldover-free landmark deformation\n\n"
      << "usage: foldfree <command> [options]     (foldfree <command> --help for a command's options)\n\n"
      << "commands:\n";
  for (const Subcommand & command : Subcommands)
  {
    out << "  " << command.Name << std::string(18 - std::strlen(command.Name), ' ') << command.Summary << "\n";
  }
  out << "\noptions:\n"
      << "  -h, --help          this text\n"
      << "  --version           the FoldFree version\n"
      << "  --extended-version  versions of FoldFree, its libraries and the compiler; the CPU and instruction sets\n"
      << "\nenvironment:\n"
      << "  FOLDFREE_INSTRUCTION_SET  baseline, x86-64-v3 (AVX2) or x86-64-v4 (AVX-512): the path of the RBF loops\n"
      << "                            (default: the best this CPU runs)\n"
      << "  FOLDFREE_DATA_DIR         where the bundled data is (default: <executable>/../share/foldfree)\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  // An interrupted run removes its temporary outputs (a destructor does not run on a signal).
  foldfree::RemoveTemporaryFilesOnSignal();
  if (argc < 2)
  {
    PrintUsage(std::cerr);
    return foldfree::ExitUsage;
  }
  // A forced instruction set (FOLDFREE_INSTRUCTION_SET) is checked before any work, not at the first kernel call.
  try
  {
    foldfree::ActiveInstructionSet();
  }
  catch (const foldfree::InputError & error)
  {
    std::cerr << "foldfree: " << error.what() << "\n";
    return foldfree::ExitUsage;
  }
  const std::string first = argv[1];
  if (first == "-h" || first == "--help" || first == "help")
  {
    PrintUsage(std::cout);
    return foldfree::ExitSuccess;
  }
  if (first == "--version")
  {
    std::cout << "foldfree " << foldfree::VersionString() << "\n";
    return foldfree::ExitSuccess;
  }
  if (first == "--extended-version")
  {
    std::cout << foldfree::ExtendedVersionString();
    return foldfree::ExitSuccess;
  }
  for (const Subcommand & command : Subcommands)
  {
    if (first == command.Name)
    {
      return command.Function(std::vector<std::string>(argv + 2, argv + argc), std::cout, std::cerr);
    }
  }
  std::cerr << "foldfree: unknown command '" << first << "'\n\n";
  PrintUsage(std::cerr);
  return foldfree::ExitUsage;
}
