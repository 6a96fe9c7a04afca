#include "ffPoissonCloning.h"

#include "ffInputError.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace foldfree
{
namespace
{

std::string
Size(Eigen::Index rows, Eigen::Index columns)
{
  return std::to_string(rows) + " x " + std::to_string(columns);
}

std::string
Position(int row, int column)
{
  return "(row " + std::to_string(row) + ", column " + std::to_string(column) + ")";
}

bool
Inside(const Eigen::ArrayXXd & image, int row, int column, Eigen::Index height, Eigen::Index width)
{
  // Compared in Eigen::Index so that row + height cannot overflow int.
  return row >= 0 && column >= 0 && Eigen::Index(row) + height <= image.rows() &&
         Eigen::Index(column) + width <= image.cols();
}

} // namespace

Eigen::ArrayXXd
PoissonClone(const Eigen::ArrayXXd & background, const Eigen::ArrayXXd & patch, int row, int column)
{
  const Eigen::Index height = patch.rows();
  const Eigen::Index width = patch.cols();
  if (height == 0 || width == 0)
  {
    throw InputError("Poisson cloning: the patch is empty (" + Size(height, width) + ")");
  }
  if (!Inside(background, row, column, height, width))
  {
    throw InputError("Poisson cloning: the " + Size(height, width) + " patch at " + Position(row, column) +
                     " does not lie inside the " + Size(background.rows(), background.cols()) + " background");
  }
  if (!background.allFinite())
  {
    throw InputError("Poisson cloning: the " + Size(background.rows(), background.cols()) +
                     " background has a value that is not finite");
  }
  if (!patch.allFinite())
  {
    throw InputError("Poisson cloning: the " + Size(height, width) + " patch has a value that is not finite");
  }

  Eigen::ArrayXXd result = background;
  const Eigen::Index innerHeight = height - 2;
  const Eigen::Index innerWidth = width - 2;
  if (innerHeight <= 0 || innerWidth <= 0)
  {
    return result; // every pixel of Omega is on its boundary, where the result is the background
  }

  // f~ = f* - g on the boundary ring of Omega (Eq. 5.11's Dirichlet values), in patch coordinates.
  const Eigen::ArrayXXd difference = background.block(row, column, height, width) - patch;

  // Eq. 5.11: Delta f~ = 0 at the interior pixels, 5-point stencil. Row r of the system is interior pixel (i, j),
  // numbered column-major like Eigen's arrays; the boundary neighbours' known f~ go to the right-hand side, which
  // keeps the matrix symmetric positive definite (4 on the diagonal, -1 per unknown neighbour).
  const auto unknown = [innerHeight](Eigen::Index i, Eigen::Index j) { return (j - 1) * innerHeight + (i - 1); };
  const Eigen::Index unknowns = innerHeight * innerWidth;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(std::size_t(5 * unknowns));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  for (Eigen::Index j = 1; j <= innerWidth; ++j)
  {
    for (Eigen::Index i = 1; i <= innerHeight; ++i)
    {
      const Eigen::Index r = unknown(i, j);
      triplets.emplace_back(r, r, 4.0);
      const Eigen::Index neighbours[4][2] = { { i - 1, j }, { i + 1, j }, { i, j - 1 }, { i, j + 1 } };
      for (const auto & [ni, nj] : neighbours)
      {
        if (ni == 0 || nj == 0 || ni == height - 1 || nj == width - 1)
        {
          rhs(r) += difference(ni, nj);
        }
        else
        {
          triplets.emplace_back(r, unknown(ni, nj), -1.0);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> laplacian(unknowns, unknowns);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());

  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver(laplacian);
  if (solver.info() != Eigen::Success)
  {
    // The Dirichlet Laplacian is always SPD, so this is CHOLMOD running out of memory, not the caller's input.
    throw std::runtime_error("Poisson cloning: CHOLMOD could not factorize the " + Size(innerHeight, innerWidth) +
                             " interior's Laplacian");
  }
  const Eigen::VectorXd interior = solver.solve(rhs);

  // Inside Omega: g + f~. The boundary ring stays the background's (g + (f* - g) = f*, without rounding).
  for (Eigen::Index j = 1; j <= innerWidth; ++j)
  {
    for (Eigen::Index i = 1; i <= innerHeight; ++i)
    {
      result(row + i, column + j) = patch(i, j) + interior(unknown(i, j));
    }
  }
  return result;
}

double
SeamGradientJump(const Eigen::ArrayXXd & image, int row, int column, int height, int width)
{
  if (height < 2 || width < 2 || !Inside(image, row, column, height, width))
  {
    throw InputError("seam gradient jump: the " + Size(height, width) + " rectangle at " + Position(row, column) +
                     " is not a rectangle of at least 2 x 2 pixels inside the " + Size(image.rows(), image.cols()) +
                     " image");
  }
  if (!image.allFinite())
  {
    throw InputError("seam gradient jump: the " + Size(image.rows(), image.cols()) +
                     " image has a value that is not finite");
  }

  const Eigen::Index bottom = Eigen::Index(row) + height - 1;
  const Eigen::Index right = Eigen::Index(column) + width - 1;
  double sum = 0.0;
  Eigen::Index count = 0;
  // One side: its pixels p = start + t * along (t < length) and outward normal n = (ni, nj).
  const auto side = [&](Eigen::Index startI,
                        Eigen::Index startJ,
                        Eigen::Index alongI,
                        Eigen::Index alongJ,
                        Eigen::Index length,
                        Eigen::Index ni,
                        Eigen::Index nj)
  {
    const Eigen::Index farI = startI + 2 * ni;
    const Eigen::Index farJ = startJ + 2 * nj;
    if (farI < 0 || farJ < 0 || farI >= image.rows() || farJ >= image.cols())
    {
      return; // the side is within 2 pixels of the image's edge: no outside to measure against
    }
    for (Eigen::Index t = 0; t < length; ++t)
    {
      const Eigen::Index i = startI + t * alongI;
      const Eigen::Index j = startJ + t * alongJ;
      const double in = image(i, j) - image(i - ni, j - nj);
      const double seam = image(i + ni, j + nj) - image(i, j);
      const double out = image(i + 2 * ni, j + 2 * nj) - image(i + ni, j + nj);
      sum += std::abs(seam - 0.5 * (in + out));
      ++count;
    }
  };
  side(row, column, 0, 1, width, -1, 0);   // top
  side(bottom, column, 0, 1, width, 1, 0); // bottom
  side(row, column, 1, 0, height, 0, -1);  // left
  side(row, right, 1, 0, height, 0, 1);    // right
  if (count == 0)
  {
    throw InputError("seam gradient jump: every side of the " + Size(height, width) + " rectangle at " +
                     Position(row, column) + " is within 2 pixels of the " + Size(image.rows(), image.cols()) +
                     " image's edge");
  }
  return sum / double(count);
}

} // namespace foldfree
