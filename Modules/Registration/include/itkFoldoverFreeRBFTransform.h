#ifndef itkFoldoverFreeRBFTransform_h
#define itkFoldoverFreeRBFTransform_h

#include "ffCompositeMap.h"
#include "ffFoldoverFreeDeformation.h"

#include "itkDefaultStaticMeshTraits.h"
#include "itkImageBase.h"
#include "itkPointSet.h"
#include "itkTransform.h"

#include <string>
#include <vector>

namespace itk
{

/** \class FoldoverFreeRBFTransform
 * \brief A landmark transform that never folds: the composite map of FoldFree's iterative RBF deformation
 * (thesis Sec. 4.2) as an itk::Transform.
 *
 * ITK's registration vocabulary: the fixed landmarks are points of the fixed (output) space, the moving landmarks where
 * each must land in the moving (input) space, and the transform maps fixed points to moving points, so
 * itk::ResampleImageFilter uses it as it uses itk::ThinPlateSplineKernelTransform. Unlike a kernel transform,
 * ComputeTransform() builds the map in steps whose lengths are bounded so that det J > 0 at every point of the
 * certified domain (a box: SetCertifiedDomain() or SetCertifiedDomainFromImage(); by default the landmarks' bounding
 * box grown by a quarter of its size), certified cell by cell (foldfree::CellCertificate), not at samples: the solve
 * does not depend on any grid, and one map serves every resolution, region and streamed piece.
 *
 * Solve once, apply anywhere: after ComputeTransform() the map is cached; TransformPoint, the analytic Jacobian with
 * respect to position (chain rule over the steps) and the inverse (GetInverseTransform(), a convergent
 * fixed-point/Newton iteration per step) are exact to machine precision and thread safe, so the transform plugs into
 * stock ITK: ResampleImageFilter, TransformToDisplacementFieldFilter, TransformJacobianDeterminantImageSource, and
 * through them StreamingImageFilter and streaming ImageFileWriters.
 *
 * The whole map is the transform's FixedParameters (ffCompositeMapParameters.h), so TransformFileWriter and
 * TransformFileReader store it in .h5, .tfm and .txt files and read it back bit for bit; call
 * itk::RegisterFoldoverFreeTransforms() (itkFoldoverFreeTransformFactory.h) before reading. It has no optimizable
 * parameters.
 *
 * ComputeTransform() runs the solve in a tbb::task_arena of GetNumberOfWorkUnits() threads (default: ITK's global
 * default, ITK_GLOBAL_DEFAULT_NUMBER_OF_THREADS), and invokes an IterationEvent and a ProgressEvent after every step
 * (GetCurrentIteration(), GetProgress()).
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
  using typename Superclass::FixedParametersValueType;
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
  SetFixedLandmarks(PointSetType * landmarks);
  itkGetModifiableObjectMacro(FixedLandmarks, PointSetType);

  /** Moving-space landmarks C*, in the same order as the fixed landmarks. */
  void
  SetMovingLandmarks(PointSetType * landmarks);
  itkGetModifiableObjectMacro(MovingLandmarks, PointSetType);

  /** The wave-1 names (itk::KernelTransform's): deprecated, removed after 0.2. */
  [[deprecated("use SetFixedLandmarks (ITK's Fixed/Moving vocabulary); removed after FoldFree 0.2")]] void
  SetSourceLandmarks(PointSetType * landmarks)
  {
    this->SetFixedLandmarks(landmarks);
  }
  [[deprecated("use SetMovingLandmarks (ITK's Fixed/Moving vocabulary); removed after FoldFree 0.2")]] void
  SetTargetLandmarks(PointSetType * landmarks)
  {
    this->SetMovingLandmarks(landmarks);
  }
  [[deprecated("use GetFixedLandmarks; removed after FoldFree 0.2")]] PointSetType *
  GetSourceLandmarks()
  {
    return this->GetFixedLandmarks();
  }
  [[deprecated("use GetMovingLandmarks; removed after FoldFree 0.2")]] PointSetType *
  GetTargetLandmarks()
  {
    return this->GetMovingLandmarks();
  }

  /** Optional points (#X by NDimensions, fixed space) at which det J > 0 is also checked, besides the certified
   * domain (and the only guarantee when Certify is off). */
  void
  SetSamplePoints(PointMatrixType samples);
  const PointMatrixType &
  GetSamplePoints() const
  {
    return m_SamplePoints;
  }

  /** The radial basis function (default biharmonic, phi(r) = r, ITK's 3-D thin-plate spline kernel). */
  void
  SetKernel(const foldfree::RadialKernel & kernel);
  const foldfree::RadialKernel &
  GetKernel() const
  {
    return m_Options.Kernel;
  }
  /** s in delta = min(1, s * bound) (Eq. 4.15); the strict bound needs s in (0, 1). Default 0.9. */
  itkSetClampMacro(SafetyFactor, double, 1e-6, 1.0 - 1e-6);
  itkGetConstMacro(SafetyFactor, double);
  /** The solve stops when every landmark is this close to its target (mm). Default 1e-3. */
  itkSetClampMacro(Tolerance, double, 1e-12, NumericTraits<double>::max());
  itkGetConstMacro(Tolerance, double);
  itkSetClampMacro(MaximumNumberOfIterations, unsigned int, 1, 1000000);
  itkGetConstMacro(MaximumNumberOfIterations, unsigned int);
  /** Reroute landmark pairs whose straight paths would cross (Sec. 3.4.4). Default on. */
  itkSetMacro(RerouteCrossingPaths, bool);
  itkGetConstMacro(RerouteCrossingPaths, bool);
  itkBooleanMacro(RerouteCrossingPaths);
  /** Certify det J > 0 on the whole certified domain (cells), not only at the sample points. Default on. */
  itkSetMacro(Certify, bool);
  itkGetConstMacro(Certify, bool);
  itkBooleanMacro(Certify);
  /** K: every singular value of the Jacobian stays in [1/K, K] on the certified domain; +infinity (the default): no
   * bound beyond det J > 0. */
  itkSetClampMacro(MaximumDistortion, double, 1.0, NumericTraits<double>::infinity());
  itkGetConstMacro(MaximumDistortion, double);

  /** The box (fixed space, LPS mm) on which det J > 0 is certified. Both corners unset (the default): the landmarks'
   * bounding box grown by a quarter of its largest side. */
  void
  SetCertifiedDomain(const InputPointType & lower, const InputPointType & upper);
  /** The box of an image's voxels (their edges), grown by one voxel: what a resampler onto that grid evaluates. */
  void
  SetCertifiedDomainFromImage(const ImageBase<NDimensions> * image);
  /** The box certified by the last solve (or read with the map); empty before. */
  const foldfree::CertificateSummary &
  GetCertificate() const
  {
    return m_Map.GetCertificate();
  }

  /** Threads of the solve's tbb::task_arena. Default: MultiThreaderBase::GetGlobalDefaultNumberOfThreads(). */
  itkSetClampMacro(NumberOfWorkUnits, ThreadIdType, 1, ITK_MAX_THREADS);
  itkGetConstMacro(NumberOfWorkUnits, ThreadIdType);

  /** Everything at once, including what has no setter of its own (crossing fraction, stall detection, the
   * certificate's cells and stencil spacing, a step limiter, an observer); see
   * foldfree::FoldoverFreeDeformationOptions. The setters above change the same values. */
  void
  SetOptions(const OptionsType & options);
  OptionsType
  GetOptions() const;

  /** Solves for the map: fixed landmarks to moving landmarks. Throws itk::ExceptionObject with Core's message on
   * invalid input (count mismatch, coincident or degenerate landmarks, NaN, invalid options). */
  void
  ComputeTransform();

  /** During ComputeTransform (an IterationEvent observer): the step just taken, and the share of the solve done. */
  const IterationRecordType &
  GetCurrentIteration() const
  {
    return m_CurrentIteration;
  }
  itkGetConstMacro(Progress, double);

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
  /** Why the last solve stopped (converged, iteration limit, stall), as the solver says it. */
  itkGetConstReferenceMacro(StopReason, std::string);
  /** Distinct landmark pairs the solve rerouted through waypoints at some step (Sec. 3.4.4). */
  itkGetConstMacro(ReroutedPairs, unsigned int);

  /** When on, the transform is the inverse map (moving to fixed); GetInverseTransform() returns such a copy. */
  itkGetConstMacro(Inverse, bool);
  /** Each step of the inverse is solved to this distance (mm). */
  void
  SetInverseTolerance(double tolerance);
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

  /** No optimizable parameters: only an empty array is accepted (ITK's transform machinery copies it). */
  void
  SetParameters(const ParametersType & parameters) override;
  /** The whole map (ffCompositeMapParameters.h): what TransformFileWriter stores. An empty array is the identity. */
  void
  SetFixedParameters(const FixedParametersType & parameters) override;
  void
  CopyInFixedParameters(const FixedParametersValueType * begin, const FixedParametersValueType * end) override;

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
  /** Keeps m_FixedParameters equal to the map (the array TransformFileWriter reads). */
  void
  UpdateFixedParameters();

  PointSetPointer m_FixedLandmarks;
  PointSetPointer m_MovingLandmarks;
  PointMatrixType m_SamplePoints;
  // Kernel, crossing, stall, certificate details, limiter and observer; the values with setters are members.
  OptionsType m_Options;
  double m_SafetyFactor{ 0.9 };
  double m_Tolerance{ 1e-3 };
  unsigned int m_MaximumNumberOfIterations{ 100 };
  bool m_RerouteCrossingPaths{ true };
  bool m_Certify{ true };
  double m_MaximumDistortion{ NumericTraits<double>::infinity() };
  ThreadIdType m_NumberOfWorkUnits{ 1 };
  IterationRecordType m_CurrentIteration{};
  double m_Progress{ 0.0 };
  CompositeMapType m_Map;
  std::vector<IterationRecordType> m_Iterations;
  bool m_Converged{ false };
  double m_Residual{ 0.0 };
  std::string m_StopReason;
  unsigned int m_ReroutedPairs{ 0 };
  bool m_Inverse{ false };
  double m_InverseTolerance{ 1e-10 };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkFoldoverFreeRBFTransform.hxx"
#endif

#endif
