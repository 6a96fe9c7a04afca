#pragma once

// A dense ITK image written as a .vdb file (a dense warp's output as a sparse grid). No OpenVDB header here: the dense
// warp command includes this one. The other way round: ffVDBGridAsImage.h.
#include "itkImage.h"

#include <string>

namespace foldfree
{

/** Writes a 3-D float image as a .vdb grid named `gridName`: voxels that differ from `background` are active, the
 * grid's transform is the image's geometry. `path` is the (staged) file written, `finalPath` names it in errors.
 * Throws InputError when every voxel equals the background (the .vdb would be empty). */
void
WriteImageAsVDB(const itk::Image<float, 3> * image,
                const std::string & path,
                const std::string & finalPath,
                const std::string & gridName,
                float background);

} // namespace foldfree
