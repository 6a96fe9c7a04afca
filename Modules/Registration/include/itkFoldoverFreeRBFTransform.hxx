#ifndef itkFoldoverFreeRBFTransform_hxx
#define itkFoldoverFreeRBFTransform_hxx

#include "itkFoldoverFreeRBFTransform.h"

#include "ffCompositeMapParameters.h"
#include "ffInputError.h"
#include "ffRegularGrid.h"

#include "itkContinuousIndex.h"
#include "itkEventObject.h"
#include "itkMultiThreaderBase.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk
{

template <typename TParametersValueType, unsigned int NDimensions>
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::FoldoverFreeRBFTransform()
  : Superclass(0),
    m_FixedLandmarks(PointSetType::New()),
    m_MovingLandmarks(PointSetType::New()),
    m_NumberOfWorkUnits(MultiThreaderBase::GetGlobalDefaultNumberOfThreads())
{
  UpdateFixedParameters();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetFixedLandmarks(PointSetType * landmarks)
{
  if (m_FixedLandmarks != landmarks)
  {
    m_FixedLandmarks = landmarks;
    this->Modified();
  }
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetMovingLandmarks(PointSetType * landmarks)
{
  if (m_MovingLandmarks != landmarks)
  {
    m_MovingLandmarks = landmarks;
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
  m_SafetyFactor = options.SafetyFactor;
  m_Tolerance = options.Tolerance;
  m_MaximumNumberOfIterations = options.MaximumIterations;
  m_RerouteCrossingPaths = options.RerouteCrossingPaths;
  m_Certify = options.Certificate.Enabled;
  m_MaximumDistortion = options.Certificate.MaximumDistortion;
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
auto
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::GetOptions() const -> OptionsType
{
  OptionsType options = m_Options;
  options.SafetyFactor = m_SafetyFactor;
  options.Tolerance = m_Tolerance;
  options.MaximumIterations = m_MaximumNumberOfIterations;
  options.RerouteCrossingPaths = m_RerouteCrossingPaths;
  options.Certificate.Enabled = m_Certify;
  options.Certificate.MaximumDistortion = m_MaximumDistortion;
  return options;
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetKernel(const foldfree::RadialKernel & kernel)
{
  m_Options.Kernel = kernel;
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetCertifiedDomain(const InputPointType & lower,
                                                                                const InputPointType & upper)
{
  m_Options.Certificate.DomainLower.resize(NDimensions);
  m_Options.Certificate.DomainUpper.resize(NDimensions);
  for (unsigned int d = 0; d < NDimensions; ++d)
  {
    m_Options.Certificate.DomainLower(d) = static_cast<double>(lower[d]);
    m_Options.Certificate.DomainUpper(d) = static_cast<double>(upper[d]);
  }
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetCertifiedDomainFromImage(
  const ImageBase<NDimensions> * image)
{
  if (image == nullptr)
  {
    itkExceptionMacro("SetCertifiedDomainFromImage: no image");
  }
  const auto region = image->GetLargestPossibleRegion();
  const auto spacing = image->GetSpacing();
  const double margin = *std::max_element(spacing.Begin(), spacing.End());
  InputPointType lower;
  InputPointType upper;
  lower.Fill(std::numeric_limits<ScalarType>::infinity());
  upper.Fill(-std::numeric_limits<ScalarType>::infinity());
  // The corners of the voxels' edges, in physical space (the direction may turn the box).
  for (unsigned int corner = 0; corner < (1u << NDimensions); ++corner)
  {
    ContinuousIndex<double, NDimensions> index;
    for (unsigned int d = 0; d < NDimensions; ++d)
    {
      index[d] = double(region.GetIndex(d)) - 0.5 + (((corner >> d) & 1u) ? double(region.GetSize(d)) : 0.0);
    }
    Point<double, NDimensions> point;
    image->TransformContinuousIndexToPhysicalPoint(index, point);
    for (unsigned int d = 0; d < NDimensions; ++d)
    {
      lower[d] = std::min<ScalarType>(lower[d], point[d] - margin);
      upper[d] = std::max<ScalarType>(upper[d], point[d] + margin);
    }
  }
  this->SetCertifiedDomain(lower, upper);
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetInverseTolerance(double tolerance)
{
  if (!(tolerance > 0.0))
  {
    itkExceptionMacro("InverseTolerance must be greater than 0, not " << tolerance);
  }
  m_InverseTolerance = tolerance;
  UpdateFixedParameters();
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::UpdateFixedParameters()
{
  const std::vector<double> values =
    foldfree::CompositeMapToParameters<NDimensions>(m_Map, m_Inverse, m_InverseTolerance);
  this->m_FixedParameters.SetSize(static_cast<SizeValueType>(values.size()));
  std::copy(values.begin(), values.end(), this->m_FixedParameters.begin());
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
  const PointMatrixType fixed = LandmarkMatrix(m_FixedLandmarks, "fixed");
  const PointMatrixType moving = LandmarkMatrix(m_MovingLandmarks, "moving");
  OptionsType options = this->GetOptions();
  PointMatrixType samples = m_SamplePoints;
  if (options.Certificate.Enabled && options.Certificate.DomainLower.size() == 0 && fixed.rows() > 0)
  {
    // The map differs most from its affine part near the landmarks: certify their box grown by a quarter.
    const Eigen::VectorXd low = fixed.colwise().minCoeff().transpose();
    const Eigen::VectorXd high = fixed.colwise().maxCoeff().transpose();
    const double margin = std::max(0.25 * (high - low).maxCoeff(), 1.0);
    options.Certificate.DomainLower = low.array() - margin;
    options.Certificate.DomainUpper = high.array() + margin;
  }
  if (!options.Certificate.Enabled && samples.rows() == 0 && fixed.rows() > 0)
  {
    // Without the certificate, det J > 0 holds at samples only: a grid around the landmarks.
    constexpr int perAxis = 32;
    const foldfree::VectorType<NDimensions> low = fixed.colwise().minCoeff().transpose();
    const foldfree::VectorType<NDimensions> high = fixed.colwise().maxCoeff().transpose();
    const foldfree::VectorType<NDimensions> margin = 0.25 * (high - low);
    samples = foldfree::RegularGrid<NDimensions>(low - margin, high + margin, perAxis);
  }
  double initialResidual = 0.0;
  for (Eigen::Index k = 0; k < fixed.rows() && k < moving.rows(); ++k)
  {
    initialResidual = std::max(initialResidual, (moving.row(k) - fixed.row(k)).norm());
  }
  const auto userObserver = options.Observer;
  const double tolerance = options.Tolerance;
  m_Progress = 0.0;
  options.Observer = [this, userObserver, initialResidual, tolerance](const IterationRecordType & record)
  {
    if (userObserver)
    {
      userObserver(record);
    }
    m_CurrentIteration = record;
    m_Progress = std::max(m_Progress, foldfree::ResidualProgress(initialResidual, record.Residual, tolerance));
    this->InvokeEvent(IterationEvent());
    this->InvokeEvent(ProgressEvent());
  };
  this->InvokeEvent(StartEvent());
  try
  {
    // The solve's parallel loops run on this arena's threads only: ITK's work units reach TBB.
    tbb::task_arena arena(static_cast<int>(m_NumberOfWorkUnits));
    auto result = arena.execute(
      [&] { return foldfree::DeformFoldoverFree<NDimensions>(std::move(samples), fixed, moving, options); });
    m_Map = std::move(result.Map);
    m_Iterations = std::move(result.Iterations);
    m_Converged = result.Converged;
    m_Residual = result.Residual;
    m_StopReason = result.StopReason;
    m_ReroutedPairs = result.ReroutedPairs;
  }
  catch (const foldfree::InputError & error)
  {
    itkExceptionMacro(<< error.what());
  }
  m_Inverse = false;
  UpdateFixedParameters();
  m_Progress = 1.0;
  this->InvokeEvent(ProgressEvent());
  this->InvokeEvent(EndEvent());
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::SetCompositeMap(CompositeMapType map)
{
  m_Map = std::move(map);
  UpdateFixedParameters();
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
  this->CopyInFixedParameters(parameters.data_block(), parameters.data_block() + parameters.Size());
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::CopyInFixedParameters(
  const FixedParametersValueType * begin,
  const FixedParametersValueType * end)
{
  const std::size_t size = begin == nullptr ? 0 : static_cast<std::size_t>(end - begin);
  if (size == 0)
  {
    // ITK's copy machinery (and a fresh transform): the identity.
    m_Map = CompositeMapType();
    m_Inverse = false;
  }
  else
  {
    foldfree::CompositeMapParameterFlags flags;
    try
    {
      m_Map = foldfree::ParametersToCompositeMap<NDimensions>(begin, size, &flags);
    }
    catch (const foldfree::InputError & error)
    {
      itkExceptionMacro(<< this->GetTransformTypeAsString() << " " << error.what());
    }
    m_Inverse = flags.Inverse;
    m_InverseTolerance = flags.InverseTolerance;
  }
  m_Iterations.clear();
  m_Converged = true;
  m_Residual = 0.0;
  m_StopReason = "read from FixedParameters";
  m_ReroutedPairs = 0;
  UpdateFixedParameters();
  this->Modified();
}

template <typename TParametersValueType, unsigned int NDimensions>
bool
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::GetInverse(Self * inverse) const
{
  if (inverse == nullptr || m_Map.GetNumberOfSteps() == 0)
  {
    return false;
  }
  inverse->m_FixedLandmarks = m_MovingLandmarks;
  inverse->m_MovingLandmarks = m_FixedLandmarks;
  inverse->SetOptions(this->GetOptions());
  inverse->m_NumberOfWorkUnits = m_NumberOfWorkUnits;
  inverse->m_Map = m_Map;
  inverse->m_Iterations = m_Iterations;
  inverse->m_Converged = m_Converged;
  inverse->m_Residual = m_Residual;
  inverse->m_StopReason = m_StopReason;
  inverse->m_ReroutedPairs = m_ReroutedPairs;
  inverse->m_Inverse = !m_Inverse;
  inverse->m_InverseTolerance = m_InverseTolerance;
  inverse->UpdateFixedParameters();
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
  clone->m_FixedLandmarks = m_FixedLandmarks;
  clone->m_MovingLandmarks = m_MovingLandmarks;
  clone->m_SamplePoints = m_SamplePoints;
  clone->SetOptions(this->GetOptions());
  clone->m_NumberOfWorkUnits = m_NumberOfWorkUnits;
  clone->m_Map = m_Map;
  clone->m_Iterations = m_Iterations;
  clone->m_Converged = m_Converged;
  clone->m_Residual = m_Residual;
  clone->m_StopReason = m_StopReason;
  clone->m_ReroutedPairs = m_ReroutedPairs;
  clone->m_Inverse = m_Inverse;
  clone->m_InverseTolerance = m_InverseTolerance;
  clone->UpdateFixedParameters();
  typename LightObject::Pointer pointer = clone.GetPointer();
  return pointer;
}

template <typename TParametersValueType, unsigned int NDimensions>
void
FoldoverFreeRBFTransform<TParametersValueType, NDimensions>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  const auto count = [](const PointSetType * set) { return set && set->GetPoints() ? set->GetNumberOfPoints() : 0; };
  const foldfree::CertificateSummary & certificate = m_Map.GetCertificate();
  os << indent << "Direction: " << (m_Inverse ? "inverse (moving to fixed)" : "forward (fixed to moving)") << std::endl;
  os << indent << "FixedLandmarks: " << count(m_FixedLandmarks) << " points" << std::endl;
  os << indent << "MovingLandmarks: " << count(m_MovingLandmarks) << " points" << std::endl;
  os << indent << "SamplePoints: " << m_SamplePoints.rows() << std::endl;
  os << indent << "Kernel: " << m_Options.Kernel.Describe() << std::endl;
  os << indent << "SafetyFactor: " << m_SafetyFactor << std::endl;
  os << indent << "Tolerance: " << m_Tolerance << std::endl;
  os << indent << "MaximumNumberOfIterations: " << m_MaximumNumberOfIterations << std::endl;
  os << indent << "RerouteCrossingPaths: " << (m_RerouteCrossingPaths ? "On" : "Off") << std::endl;
  os << indent << "Certify: " << (m_Certify ? "On" : "Off") << std::endl;
  os << indent << "MaximumDistortion: " << m_MaximumDistortion << std::endl;
  os << indent << "CertifiedDomain: ";
  if (m_Options.Certificate.DomainLower.size() == NDimensions)
  {
    os << "[" << m_Options.Certificate.DomainLower.transpose() << "] to ["
       << m_Options.Certificate.DomainUpper.transpose() << "]" << std::endl;
  }
  else
  {
    os << "the fixed landmarks' box grown by a quarter" << std::endl;
  }
  os << indent << "NumberOfWorkUnits: " << m_NumberOfWorkUnits << std::endl;
  os << indent << "Steps: " << m_Map.GetNumberOfSteps() << std::endl;
  for (std::size_t k = 0; k < m_Map.GetNumberOfSteps(); ++k)
  {
    os << indent.GetNextIndent() << "step " << k + 1 << ": delta " << m_Map.GetStep(k).StepLength << ", "
       << m_Map.GetStep(k).Interpolant.GetNumberOfCentres() << " centres" << std::endl;
  }
  os << indent << "Certificate: ";
  if (certificate.Enabled)
  {
    os << "det J > 0 on [" << certificate.DomainLower.transpose() << "] to [" << certificate.DomainUpper.transpose()
       << "], singular values in [" << certificate.SingularValueLower << ", " << certificate.SingularValueUpper << "]"
       << std::endl;
  }
  else
  {
    os << "none (det J > 0 at the samples only)" << std::endl;
  }
  os << indent << "Iterations: " << m_Iterations.size() << std::endl;
  os << indent << "Converged: " << (m_Converged ? "true" : "false") << std::endl;
  os << indent << "Residual: " << m_Residual << std::endl;
  os << indent << "Progress: " << m_Progress << std::endl;
  os << indent << "InverseTolerance: " << m_InverseTolerance << std::endl;
  os << indent << "FixedParameters: " << this->m_FixedParameters.Size() << " values (the map)" << std::endl;
}

} // namespace itk

#endif
