#pragma once

#include "ffMeshPairProcessing.h"
#include "ffSurfaceRendering.h"

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

// What the command lines of `foldfree partition`, `smooth` and `skinslide` share: the options of the mesh pair M0 / Md
// (read by MeshProcessing's ReadMeshPair), the checks of their outputs before any work, the --png picture options.

/** The mesh pair options of `foldfree partition` and `foldfree skinslide`: --before, --after or --landmarks, and
 * --write-after. */
struct MeshPairSettings : MeshPairFiles
{
  std::string WriteAfter;
};

/** Adds --before, --after, -l/--landmarks and --write-after to `app`. */
void
AddMeshPairOptions(CLI::App & app, MeshPairSettings & settings);

/** The files the pair is read from (for CheckDistinctPaths). */
std::vector<std::string>
MeshPairInputs(const MeshPairSettings & settings);

/** --png and --camera. */
struct MeshPictureSettings
{
  std::string PNG;
  std::string Camera{ "left" };
};

/** Adds --png (described by `what`) and --camera to `app`. */
void
AddMeshPictureOptions(CLI::App & app, MeshPictureSettings & settings, const std::string & what);

/** Before any work: `output` and `report` (and --write-after, --png) may be written (CheckOutputPath, `overwrite`),
 * none of them is an input or another output, --write-after comes with --landmarks, and a --png has a known --camera
 * and a display to render on. Returns the rendering options with the camera set. Throws InputError naming the option
 * and the file. */
SurfaceRenderingOptions
CheckMeshCommandOutputs(const MeshPairSettings & pair,
                        const MeshPictureSettings & picture,
                        const std::string & output,
                        const std::string & report,
                        bool overwrite);

/** One line on how Md was made, when ReadMeshPair made it from --landmarks (nothing otherwise). */
void
PrintMeshPairDeformation(std::ostream & out, const MeshPair & pair);

/** The report's "inputs" of the pair: before, after and landmarks (null when not given). */
nlohmann::json
MeshPairInputsJSON(const MeshPairSettings & settings);

} // namespace foldfree
