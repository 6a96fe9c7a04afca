#ifndef itkFoldoverFreeRBFTransform_h
#define itkFoldoverFreeRBFTransform_h

#include "ffCompositeMap.h"
#include "ffFoldoverFreeDeformation.h"

#include "itkDefaultStaticMeshTraits.h"
#include "itkPointSet.h"
#include "itkTransform.h"

#include <vector>

namespace itk
{

/** \class FoldoverFreeRBFTransform
 * \brief A landmark transform that never folds: the composite map of FoldFree's iterative RBF deformation
 * (thesis Sec. 4.2) as an itk::Transform.
 *
 * Landmarks are set as for itk::KernelTransform: source = fixed-space landmarks, target = moving-space landmarks.
 * The transform maps fixed (output) points to moving (input) points, so itk::ResampleImageFilter uses it as it
 * uses itk::ThinPlateSplineKernelTransform. Unlike a kernel transform, ComputeTransform() builds the map in
 * steps whose lengths are bounded (Eq. 4.15) so that det J > 0 at every sample point: the landmarks plus the
 * points of SetSamplePoints() (by default a 32^N grid over the landmarks' bounding box, grown by a quarter of its
 * size). For an image, give the output voxel centres (itk::FoldoverFreeLandmarkWarpImageFilter does).
 *
 * The map is a chain of smooth steps, so TransformPoint, the Jacobian with respect to position (chain rule) and
 * the inverse (GetInverseTransform(), a convergent fixed-point/Newton iteration per step) are exact to machine
 * precision, not interpolated from a field. The transform has no optimizable parameters; its state is the map
 * (SetCompositeMap(), foldfree::WriteCompositeMap() to save it).
 *
 * Thread safe: TransformPoint and the Jacobian may be called concurrently once the map is computed.
 * \ingroup FoldFreeRegistration
 */
template <typename TParametersValueType = double, unsigned int NDimensions = 3>
class ITK_TEMPLATE_EXPORT FoldoverFreeRBFTransform : public Transform<TParametersValueType, NDimensions, NDimensions>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(FoldoverFreeRBFTransform);

  using Self = FoldoverFreeRBFTransform;
  using Superclass = Transform<TParametersValueType, NDimensions, NDimensions>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self) itkTypeMacro(FoldoverFreeRBFTransform, Transform);

  static constexpr unsigned int SpaceDimension = NDimensions;

  using typename Superclass::FixedParametersType;
  using typename Superclass::InputCovariantVectorType;
  using typename Superclass::InputPointType;
  using typename Superclass::InputVectorType;
  using typename Superclass::InputVnlVectorType;
  using typename Superclass::InverseJacobianPositionType;
  using typename Superclass::InverseTransformBasePointer;
  using typename Superclass::JacobianPositionType;
  using typename Superclass::JacobianType;
  using typename Superclass::OutputCovariantVectorType;
  using typename Superclass::OutputPointType;
  using typename Superclass::OutputVectorType;
  using typename Superclass::OutputVnlVectorType;
  using typename Superclass::ParametersType;
  using typename Superclass::ScalarType;
  using typename Superclass::TransformCategoryEnum;

  using PointSetTraitsType =
    DefaultStaticMeshTraits<TParametersValueType, NDimensions, NDimensions, TParametersValueType, TParametersValueType>;
  using PointSetType = PointSet<InputPointType, NDimensions, PointSetTraitsType>;
  using PointSetPointer = typename PointSetType::Pointer;

  using CompositeMapType = foldfree::CompositeMap<NDimensions>;
  using PointMatrixType = foldfree::PointMatrix<NDimensions>;
  using OptionsType = foldfree::FoldoverFreeDeformationOptions;
  using IterationRecordType = foldfree::IterationRecord;

  /** Fixed-space landmarks C^(0). */
  void
  SetSourceLandmarks(PointSetType * landmarks);
  itkGetModifiableObjectMacro(SourceLandmarks, PointSetType);

  /** Moving-space landmarks C*, in the same order as the source landmarks. */
  void
  SetTargetLandmarks(PointSetType * landmarks);
  itkGetModifiableObjectMacro(TargetLandmarks, PointSetType);

  /** Points (#X by NDimensions, fixed space) at which det J > 0 is guaranteed, in addition to the landmarks. */
  void
  SetSamplePoints(PointMatrixType samples);

  /** Kernel, safety factor, tolerance, iteration limit, rerouting, observer; see
   * foldfree::FoldoverFreeDeformationOptions. */
  void
  SetOptions(const OptionsType & options);
  const OptionsType &
  GetOptions() const
  {
    return m_Options;
  }

  /** Solves for the map: source landmarks to target landmarks. Throws itk::ExceptionObject with Core's message on
   * invalid input (count mismatch, coincident or degenerate landmarks, NaN, invalid options). */
  void
  ComputeTransform();

  /** Uses a map computed elsewhere (by the warp filter on its voxel grid, or read from a transform file). */
  void
  SetCompositeMap(CompositeMapType map);
  const CompositeMapType &
  GetCompositeMap() const
  {
    return m_Map;
  }

  /** The solver's per-iteration records, whether every landmark reached its target within the tolerance, and
   * the largest remaining landmark distance (valid after ComputeTransform()). */
  const std::vector<IterationRecordType> &
  GetIterations() const
  {
    return m_Iterations;
  }
  itkGetConstMacro(Converged, bool);
  itkGetConstMacro(Residual, double);

  /** When on, the transform is the inverse map (moving to fixed); GetInverseTransform() returns such a copy. */
  itkGetConstMacro(Inverse, bool);
  /** Each step of the inverse is solved to this distance (mm). */
  itkSetMacro(InverseTolerance, double);
  itkGetConstMacro(InverseTolerance, double);

  OutputPointType
  TransformPoint(const InputPointType & point) const override;

  using Superclass::TransformVector;
  OutputVectorType
  TransformVector(const InputVectorType &) const override
  {
    itkExceptionMacro("TransformVector(vector) needs a position for a non-linear transform; use "
                      "TransformVector(vector, point)");
  }
  OutputVnlVectorType
  TransformVector(const InputVnlVectorType &) const override
  {
    itkExceptionMacro("TransformVector(vector) needs a position for a non-linear transform; use "
                      "TransformVector(vector, point)");
  }

  using Superclass::TransformCovariantVector;
  OutputCovariantVectorType
  TransformCovariantVector(const InputCovariantVectorType &) const override
  {
    itkExceptionMacro("TransformCovariantVector(vector) needs a position for a non-linear transform; use "
                      "TransformCovariantVector(vector, point)");
  }

  /** d T / d x at `point` by the chain rule over the steps (for the inverse: the inverse of the forward Jacobian
   * at the preimage). */
  void
  ComputeJacobianWithRespectToPosition(const InputPointType & point, JacobianPositionType & jacobian) const override;
  using Superclass::ComputeJacobianWithRespectToPosition;

  /** No optimizable parameters: the Jacobian with respect to parameters has zero columns. */
  void
  ComputeJacobianWithRespectToParameters(const InputPointType &, JacobianType & jacobian) const override
  {
    jacobian.SetSize(NDimensions, 0);
  }

  /** The transform is defined by its landmarks and map, not by parameters: only empty parameter arrays are
   * accepted, so that ITK's transform machinery can copy it. */
  void
  SetParameters(const ParametersType & parameters) override;
  void
  SetFixedParameters(const FixedParametersType & parameters) override;

  InverseTransformBasePointer
  GetInverseTransform() const override;

  /** Fills `inverse` with the inverse of this transform; false if there is no map yet. */
  bool
  GetInverse(Self * inverse) const;

  bool
  IsLinear() const override
  {
    return false;
  }

  TransformCategoryEnum
  GetTransformCategory() const override
  {
    return TransformCategoryEnum::Spline;
  }

protected:
  FoldoverFreeRBFTransform();
  ~FoldoverFreeRBFTransform() override = default;

  typename LightObject::Pointer
  InternalClone() const override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  PointMatrixType
  LandmarkMatrix(const PointSetType * landmarks, const char * which) const;

  PointSetPointer m_SourceLandmarks;
  PointSetPointer m_TargetLandmarks;
  PointMatrixType m_SamplePoints;
  OptionsType m_Options;
  CompositeMapType m_Map;
  std::vector<IterationRecordType> m_Iterations;
  bool m_Converged{ false };
  double m_Residual{ 0.0 };
  bool m_Inverse{ false };
  double m_InverseTolerance{ 1e-10 };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkFoldoverFreeRBFTransform.hxx"
#endif

#endif
