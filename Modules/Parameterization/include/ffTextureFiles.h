#pragma once

#include "ffTriangleMeshTopology.h"

#include <string>
#include <vector>

namespace foldfree
{

/** Interior positional constraints of a texture map: input-mesh vertex indices and their target (u, v). */
struct TextureConstraints
{
  std::vector<int> Vertices;
  /** #C by 2, in [0, 1]^2. */
  PointMatrix<2> Targets;
};

/** Reads a CSV with header `vertex,u,v` (0-based vertex index; targets in [0, 1]^2; blank lines and lines starting with
 * # are skipped). Throws InputError beginning with "constraints file 'PATH'" and naming the line and field: a missing
 * file, a missing column, a vertex that is not a non-negative integer, a target outside [0, 1]^2 or not a number, no
 * rows. */
TextureConstraints
ReadTextureConstraints(const std::string & path);

/** Writes a Wavefront OBJ: `v` rows (the vertices in order), `vt` rows (the uv, one per vertex), `f a/a b/b c/c`
 * (1-based). With a `materialLibrary` (an .mtl file name, relative to the OBJ's folder) it refers to it with
 * mtllib and `usemtl texture`. Written through a temporary file; throws InputError naming the file when it cannot be
 * written. */
void
WriteTexturedOBJ(const std::string & path,
                 const PointMatrix<3> & vertices,
                 const PointMatrix<2> & uv,
                 const TriangleMatrix & triangles,
                 const std::string & materialLibrary = "");

/** Writes an .mtl with the material "texture" (white, no specular) whose map_Kd is `textureImage`, written as given
 * (viewers resolve a relative path from the .mtl's folder). Throws InputError naming the file. */
void
WriteTextureMaterial(const std::string & path, const std::string & textureImage);

} // namespace foldfree
