#pragma once
// The mesh parts of a `--qc-report` page (tetwarp, texmap, deform2d, isosurface): renders coloured by a per-element
// quality, planar pictures (a parameterisation, a deformed 2-D mesh), value histograms and constraint tables.
#include "ffQCReport.h"
#include "ffSurfaceRendering.h"
#include "ffTriangleSurface.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** RenderSurfacesToPNG into memory (through a temporary file, removed). Throws what RenderSurfacesToPNG throws. */
QCPicture
RenderSurfacesToPicture(const std::vector<RenderedSurface> & surfaces, const SurfaceRenderingOptions & options);

/** Renders `surfaces` side by side (left to right as given), each triangle in the colour of its value, from the
 * anterior and the left (RenderFaceValuesToPNG), and adds the pictures with `bar`. Without a display a paragraph says
 * why instead. `captions` name the surfaces in order. */
void
AddFaceValueRenders(QCReport & report,
                    const std::vector<TriangleSurface> & surfaces,
                    const std::vector<Eigen::VectorXd> & faceValues,
                    const std::vector<std::string> & captions,
                    const QCColourBar & bar);

/** Renders `surfaces` (with vertex scalars or fixed colours) from the anterior and the left and adds the pictures. */
void
AddSurfaceRenders(QCReport & report,
                  const std::vector<RenderedSurface> & surfaces,
                  const std::string & caption,
                  const SurfaceRenderingOptions & options);

/** A histogram of `values` over their range, widened to hold `mark` (e.g. 0, where an element inverts). */
void
AddValueHistogram(QCReport & report,
                  const Eigen::VectorXd & values,
                  const std::string & title,
                  const std::string & quantity,
                  double mark,
                  const std::string & markLabel);

/** The rows of `positions` at `vertices` (constrained vertices' positions), in order. */
Eigen::MatrixXd
RowsAt(const Eigen::MatrixXd & positions, const std::vector<int> & vertices);

/** "vertex 12", ... for the constraint table. */
std::vector<std::string>
VertexNames(const std::vector<int> & vertices);

/** The constraint table (id "landmarks"): name, where each point started, its target, where it ended and the
 * distance to the target; `residuals` are shown exactly as given. Rows of any dimension (2 or 3 columns). */
void
AddConstraintTable(QCReport & report,
                   const std::vector<std::string> & names,
                   const Eigen::MatrixXd & sources,
                   const Eigen::MatrixXd & targets,
                   const Eigen::MatrixXd & reached,
                   const Eigen::VectorXd & residuals,
                   const std::string & unit);

} // namespace foldfree
