// Reads two Slicer landmark files with Core alone, moves the fixed landmarks onto the moving ones foldover-free, and
// checks the composite map at a grid of points around them: det J > 0 everywhere, every landmark where it was asked.
#include "ffFoldoverFreeDeformation.h"
#include "ffLandmarkFileIO.h"

#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: " << argv[0] << " fixed.fcsv moving.fcsv\n";
    return 2;
  }
  try
  {
    const foldfree::LandmarkPairs pairs = foldfree::ReadLandmarkPairs(argv[1], argv[2]);
    const foldfree::PointMatrix<3> fixed = pairs.Fixed;
    const foldfree::PointMatrix<3> moving = pairs.Moving;
    // Samples: a 21^3 grid over the landmarks' box, grown by a quarter on every side.
    const Eigen::RowVector3d lower = fixed.colwise().minCoeff(), upper = fixed.colwise().maxCoeff();
    const Eigen::RowVector3d margin = 0.25 * (upper - lower), low = lower - margin, extent = upper - lower + 2 * margin;
    constexpr int perAxis = 21;
    foldfree::PointMatrix<3> samples(perAxis * perAxis * perAxis, 3);
    for (int i = 0; i < samples.rows(); ++i)
    {
      const Eigen::RowVector3d fraction(i % perAxis, (i / perAxis) % perAxis, i / (perAxis * perAxis));
      samples.row(i) = low + (fraction / (perAxis - 1)).cwiseProduct(extent);
    }
    const foldfree::FoldoverFreeDeformation<3> solver;
    const foldfree::DeformationResult<3> result = solver.Solve(samples, fixed, moving);
    std::cout << pairs.Fixed.rows() << " landmark pairs: converged " << (result.Converged ? "yes" : "no") << " after "
              << result.Iterations.size() << " steps, residual " << result.Residual << " mm, min det J "
              << result.MinimumJacobianDeterminant() << " at " << samples.rows() << " grid points\n";
    return result.Converged && result.MinimumJacobianDeterminant() > 0.0 ? 0 : 1;
  }
  catch (const std::exception & error)
  {
    std::cerr << error.what() << "\n";
    return 1;
  }
}
