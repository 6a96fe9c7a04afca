#pragma once

#include "ffMeshSmoothing.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

// What `foldfree partition`, `smooth` and `skinslide` share: the mesh pair M0 / Md, the checks of their outputs before
// any work, the --png picture options, and the triangle-quality record of their reports.

/** The mesh pair M0 / Md of `foldfree partition` and `foldfree skinslide`: Md read from a file with the same
 * connectivity, or made from M0 by the foldover-free Core map of a landmark pair CSV. */
struct MeshPairSettings
{
  std::string Before;
  std::string After;
  std::string Landmarks;
  std::string WriteAfter;
};

/** Adds --before, --after, -l/--landmarks and --write-after to `app`. */
void
AddMeshPairOptions(CLI::App & app, MeshPairSettings & settings);

/** What ReadMeshPair read or made. */
struct MeshPair
{
  TriangleSurface Before;
  /** Md: the vertices of --after, or M0's vertices moved by the Core map; M0's triangles. */
  TriangleSurface After;
  std::size_t BoundaryLoops{ 0 };
  /** With --landmarks: landmarks, iterations, residual, minimum det J, rerouted pairs (null otherwise). */
  nlohmann::json Deformation;
};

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

/** The report record of a TriangleQuality. */
nlohmann::json
TriangleQualityJSON(const TriangleQuality & quality);

/** Reads M0, and Md from --after (same vertex count and the same triangles in the same order) or from --landmarks
 * (the Core's DeformFoldoverFree of M0's vertices, which must converge). Throws InputError naming the file and the
 * option: exactly one of --after and --landmarks must be given; different connectivity; a landmark file the Core
 * cannot reach without folding; and what ReadSurface and BoundaryLoops refuse (non-manifold edges, inconsistent
 * orientation). */
MeshPair
ReadMeshPair(const MeshPairSettings & settings);

} // namespace foldfree
