#ifndef itkFoldoverFreeRBFTransform_hxx
#define itkFoldoverFreeRBFTransform_hxx

#include "itkFoldoverFreeRBFTransform.h"

#include "ffInputError.h"
#include "ffRegularGrid.h"

#include <cmath>

namespace itk
{

template <typename TParametersValueType, unsigned int NDimensions>
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::FoldoverFreeRBFTransform()
  : Superclass(0), m_SourceLandmarks(PointSetType::New()), m_TargetLandmarks(PointSetType::New())
{
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetSourceLandmarks(PointSetType * landmarks)
{
  if (m_SourceLandmarks != landmarks)
  {
    m_SourceLandmarks = landmarks;
    this->Modified();
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetTargetLandmarks(PointSetType * landmarks)
{
  if (m_TargetLandmarks != landmarks)
  {
    m_TargetLandmarks = landmarks;
    this->Modified();
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetSamplePoints(PointMatrixType samples)
{
  m_SamplePoints = std::move(samples);
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetOptions(const OptionsType & options)
{
  m_Options = options;
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
auto
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::LandmarkMatrix(const PointSetType * landmarks,
                                                                            const char * which) const -> PointMatrixType
{
  if (landmarks == nullptr || landmarks->GetPoints() == nullptr)
  {
    itkExceptionMacro("no " << which << " landmarks set");
  }
  const auto * points = landmarks->GetPoints();
  PointMatrixType matrix(static_cast<Eigen::Index>(points->Size()), NDimensions);
  Eigen::Index row = 0;
  for (auto it = points->Begin(); it != points->End(); ++it, ++row)
  {
    for (unsigned int d = 0; d < NDimensions; ++d)
    {
      matrix(row, d) = static_cast<double>(it.Value()[d]);
    }
  }
  return matrix;
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::ComputeTransform()
{
  const PointMatrixType source = LandmarkMatrix(m_SourceLandmarks, "source");
  const PointMatrixType target = LandmarkMatrix(m_TargetLandmarks, "target");
  PointMatrixType samples = m_SamplePoints;
  if (samples.rows() == 0 && source.rows() > 0)
  {
    // Without user samples, guarantee det J > 0 on a grid around the landmarks, where the map differs most from
    // the identity plus affine part.
    constexpr int perAxis = 32;
    const foldfree::VectorType<NDimensions> low = source.colwise().minCoeff().transpose();
    const foldfree::VectorType<NDimensions> high = source.colwise().maxCoeff().transpose();
    const foldfree::VectorType<NDimensions> margin = 0.25 * (high - low);
    samples = foldfree::RegularGrid<NDimensions>(low - margin, high + margin, perAxis);
  }
  try
  {
    auto result = foldfree::DeformFoldoverFree<NDimensions>(samples, source, target, m_Options);
    m_Map = std::move(result.Map);
    m_Iterations = std::move(result.Iterations);
    m_Converged = result.Converged;
    m_Residual = result.Residual;
  }
  catch (const foldfree::InputError & error)
  {
    itkExceptionMacro(<< error.what());
  }
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetCompositeMap(CompositeMapType map)
{
  m_Map = std::move(map);
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
auto
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::TransformPoint(const InputPointType & point) const
  -> OutputPointType
{
  foldfree::VectorType<NDimensions> x;
  for (unsigned int d = 0; d < NDimensions; ++d)
  {
    x(d) = static_cast<double>(point[d]);
  }
  foldfree::VectorType<NDimensions> y;
  if (m_Inverse)
  {
    m_Map.InverseTransformPoint(x, y, m_InverseTolerance);
  }
  else
  {
    y = m_Map.TransformPoint(x);
  }
  OutputPointType image;
  for (unsigned int d = 0; d < NDimensions; ++d)
  {
    image[d] = static_cast<ScalarType>(y(d));
  }
  return image;
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::ComputeJacobianWithRespectToPosition(
  const InputPointType & point,
  JacobianPositionType & jacobian) const
{
  foldfree::VectorType<NDimensions> x;
  for (unsigned int d = 0; d < NDimensions; ++d)
  {
    x(d) = static_cast<double>(point[d]);
  }
  foldfree::SquareMatrixType<NDimensions> J;
  if (m_Inverse)
  {
    // The inverse's Jacobian at y is the inverse of the forward Jacobian at the preimage of y.
    foldfree::VectorType<NDimensions> preimage;
    m_Map.InverseTransformPoint(x, preimage, m_InverseTolerance);
    foldfree::SquareMatrixType<NDimensions> forward;
    m_Map.TransformPoint(preimage, forward);
    J = forward.inverse();
  }
  else
  {
    m_Map.TransformPoint(x, J);
  }
  for (unsigned int i = 0; i < NDimensions; ++i)
  {
    for (unsigned int j = 0; j < NDimensions; ++j)
    {
      jacobian(i, j) = static_cast<ScalarType>(J(i, j));
    }
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetParameters(const ParametersType & parameters)
{
  if (parameters.Size() != 0)
  {
    itkExceptionMacro("FoldoverFreeRBFTransform has no optimizable parameters; got " << parameters.Size());
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetFixedParameters(const FixedParametersType & parameters)
{
  if (parameters.Size() != 0)
  {
    itkExceptionMacro("FoldoverFreeRBFTransform has no fixed parameters (its map is set with SetCompositeMap or "
                      "computed from landmarks); got "
                      << parameters.Size());
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
bool
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::GetInverse(Self * inverse) const
{
  if (inverse == nullptr || m_Map.GetNumberOfSteps() == 0)
  {
    return false;
  }
  inverse->m_SourceLandmarks = m_TargetLandmarks;
  inverse->m_TargetLandmarks = m_SourceLandmarks;
  inverse->m_Options = m_Options;
  inverse->m_Map = m_Map;
  inverse->m_Iterations = m_Iterations;
  inverse->m_Converged = m_Converged;
  inverse->m_Residual = m_Residual;
  inverse->m_Inverse = !m_Inverse;
  inverse->m_InverseTolerance = m_InverseTolerance;
  inverse->Modified();
  return true;
}

template <typename TParametersValueType, unsigned int NDimensions>
auto
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::GetInverseTransform() const -> InverseTransformBasePointer
{
  auto inverse = Self::New();
  return GetInverse(inverse) ? inverse.GetPointer() : nullptr;
}

template <typename TParametersValueType, unsigned int NDimensions>
typename LightObject::Pointer
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::InternalClone() const
{
  auto clone = Self::New();
  clone->m_SourceLandmarks = m_SourceLandmarks;
  clone->m_TargetLandmarks = m_TargetLandmarks;
  clone->m_SamplePoints = m_SamplePoints;
  clone->m_Options = m_Options;
  clone->m_Map = m_Map;
  clone->m_Iterations = m_Iterations;
  clone->m_Converged = m_Converged;
  clone->m_Residual = m_Residual;
  clone->m_Inverse = m_Inverse;
  clone->m_InverseTolerance = m_InverseTolerance;
  typename LightObject::Pointer pointer = clone.GetPointer();
  return pointer;
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  const auto count = [](const PointSetType * set) { return set && set->GetPoints() ? set->GetNumberOfPoints() : 0; };
  os << indent << "Direction: " << (m_Inverse ? "inverse (moving to fixed)" : "forward (fixed to moving)") << std::endl;
  os << indent << "SourceLandmarks: " << count(m_SourceLandmarks) << " points" << std::endl;
  os << indent << "TargetLandmarks: " << count(m_TargetLandmarks) << " points" << std::endl;
  os << indent << "SamplePoints: " << m_SamplePoints.rows() << std::endl;
  os << indent << "Kernel: " << m_Options.Kernel.Describe() << std::endl;
  os << indent << "SafetyFactor: " << m_Options.SafetyFactor << std::endl;
  os << indent << "Tolerance: " << m_Options.Tolerance << std::endl;
  os << indent << "MaximumIterations: " << m_Options.MaximumIterations << std::endl;
  os << indent << "RerouteCrossingPaths: " << (m_Options.RerouteCrossingPaths ? "On" : "Off") << std::endl;
  os << indent << "Steps: " << m_Map.GetNumberOfSteps() << std::endl;
  for (std::size_t k = 0; k < m_Map.GetNumberOfSteps(); ++k)
  {
    os << indent.GetNextIndent() << "step " << k + 1 << ": delta " << m_Map.GetStep(k).StepLength << ", "
       << m_Map.GetStep(k).Interpolant.GetNumberOfCentres() << " centres" << std::endl;
  }
  os << indent << "Converged: " << (m_Converged ? "true" : "false") << std::endl;
  os << indent << "Residual: " << m_Residual << std::endl;
  os << indent << "InverseTolerance: " << m_InverseTolerance << std::endl;
}

} // namespace itk

#endif
