#pragma once

#include <Eigen/Core>

namespace foldfree
{

/** Poisson cloning of a rectangular patch (thesis Eq. 5.11, Sec. 5.3, after Perez et al. 2003): the magnifier pastes
 * a super-resolution patch g into the low-resolution image f* without a visible seam.
 *
 * Images are single-channel Eigen::ArrayXXd with rows = image rows (y) and columns = x; a multi-channel caller calls
 * this per channel. The patch's top-left pixel goes to (row, column) of `background`; the pasted rectangle Omega
 * must lie fully inside the background.
 *
 * Inside Omega the result is g + f~, where f~ solves Eq. 5.11, Delta f~ = 0 in Omega with f~ = (f* - g) on its
 * boundary: the membrane interpolation of the boundary difference. Equivalently the result has the patch's
 * Laplacian inside and the background's values on the boundary. Discretization: the rectangle's outermost ring of
 * pixels is the boundary (those pixels take the background's value exactly, so the seam is continuous); the 5-point
 * Laplacian of f~ is zero at every other pixel of the rectangle; the sparse SPD system is solved by CHOLMOD
 * (supernodal LLT). Outside Omega the result is the background, bit for bit. A rectangle thinner than 3 pixels has
 * no interior, so the result is the background everywhere. The 5-point Laplacian reproduces discrete harmonic
 * differences exactly (constants, a x + b y + c, x y, x^2 - y^2), so a patch that differs from the background by one
 * of them yields the background itself.
 *
 * Throws InputError (naming the sizes and position) for an empty patch, a patch that does not lie inside the
 * background, or a non-finite value in either image.
 * \ingroup FoldFreeShapeDeformation */
Eigen::ArrayXXd
PoissonClone(const Eigen::ArrayXXd & background, const Eigen::ArrayXXd & patch, int row, int column);

/** How visible the seam of a pasted rectangle is: the mean jump of the normal derivative across the rectangle's
 * border, with the image's own slope removed.
 *
 * The rectangle is rows [row, row + height) and columns [column, column + width) of `image`. For every pixel p of
 * one of its four sides (p on the outermost ring of that side, corners included once per side they belong to) with
 * outward unit normal n, take the three differences along n
 *   d_in = I(p) - I(p - n),  d_seam = I(p + n) - I(p),  d_out = I(p + 2n) - I(p + n)
 * and the jump |d_seam - (d_in + d_out) / 2|; the result is the mean of the jumps over all such (p, side) pairs.
 * It is zero for an image that is linear along each normal, about |s| for naive pasting with a step s between the
 * patch and the background (the step sits between p and p + n), and about |s| / 2 for a step one pixel further in
 * (between p - n and p, where Poisson cloning's seam would be). A side whose stencil would leave the image (fewer
 * than 2 pixels between it and the image's edge) is skipped: it has no outside to show a seam against.
 *
 * Throws InputError (naming the sizes) if the rectangle is smaller than 2 x 2 or not inside the image, if every side
 * is skipped, or if the image has a non-finite value. */
double
SeamGradientJump(const Eigen::ArrayXXd & image, int row, int column, int height, int width);

} // namespace foldfree
