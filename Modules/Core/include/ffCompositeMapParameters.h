#pragma once

#include "ffCompositeMap.h"

#include <vector>

namespace foldfree
{

/** \file ffCompositeMapParameters.h
 * \brief A CompositeMap as one array of doubles: the FixedParameters of itk::FoldoverFreeRBFTransform, so that ITK's
 * TransformFileWriter/Reader (.h5, .tfm, .txt) store the whole map and read it back bit for bit (HDF5 keeps the
 * doubles; ITK's text files print each with the shortest decimal that reads back to it).
 *
 * Layout, version 1 (N = dimension, indices 0-based):
 * \code
 * [0] 1 (layout version)   [1] N   [2] 1 if the transform is the inverse map, else 0   [3] inverse tolerance (mm)
 * [4] K, the number of steps; then per step k = 1..K, in the order the steps are applied:
 *     kernel code (0 tps, 1 biharmonic, 2 gaussian, 3 wendland), kernel parameter (sigma / support, else 0),
 *     step length delta_k in (0, 1], C_k (centres), then C_k * N centre coordinates (row by row), C_k * N weights
 *     (row by row), N * N affine matrix (row by row), N translation
 * then the certificate: enabled (0/1), N domain lower, N domain upper, stencil spacing, maximum distortion
 *     (-1 for none), singular value lower, singular value upper
 * \endcode
 * Step k is S_k(x) = x + delta_k (sum_j w_kj phi(|x - c_kj|) + A_k x + b_k), as in the JSON transform file
 * (Documentation/TransformFile.md).
 */

/** The array of the layout above. */
template <unsigned int VDimension>
std::vector<double>
CompositeMapToParameters(const CompositeMap<VDimension> & map, bool inverse, double inverseTolerance);

/** What DecodeCompositeMapParameters read besides the map. */
struct CompositeMapParameterFlags
{
  bool Inverse{ false };
  double InverseTolerance{ 1e-10 };
};

/** Reads the layout above. Throws InputError naming the element ("FixedParameters[12] (step 2 kernel code)") when
 * the array is cut short, too long, of another dimension or version, or holds a value out of its range (every number
 * must be finite; counts must fit the rest of the array). */
template <unsigned int VDimension>
CompositeMap<VDimension>
ParametersToCompositeMap(const double * parameters, std::size_t size, CompositeMapParameterFlags * flags = nullptr);

extern template std::vector<double>
CompositeMapToParameters<2>(const CompositeMap<2> &, bool, double);
extern template std::vector<double>
CompositeMapToParameters<3>(const CompositeMap<3> &, bool, double);
extern template CompositeMap<2>
ParametersToCompositeMap<2>(const double *, std::size_t, CompositeMapParameterFlags *);
extern template CompositeMap<3>
ParametersToCompositeMap<3>(const double *, std::size_t, CompositeMapParameterFlags *);

} // namespace foldfree
