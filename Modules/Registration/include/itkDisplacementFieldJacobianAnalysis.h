#ifndef itkDisplacementFieldJacobianAnalysis_h
#define itkDisplacementFieldJacobianAnalysis_h

#include "itkImage.h"
#include "itkImageToImageFilter.h"
#include "itkMatrix.h"
#include "itkVector.h"

#include <array>
#include <vector>
#include <mutex>

namespace itk
{

/** \class DisplacementFieldJacobianAnalysis
 * \brief Jacobian determinant image and fold statistics of a displacement field, direction-correct.
 *
 * The input is a displacement field u in ITK's convention: u(x) is the displacement at the fixed-space physical
 * point x (LPS, mm) and the map is phi(x) = x + u(x). All derivatives are physical derivatives: with
 * M = Direction * diag(Spacing) (index to physical), dphi/dx = I + (du/dindex) M^-1. ITK 5.2's
 * DisplacementFieldJacobianDeterminantFilter divides by the spacing but ignores the direction, so it is wrong
 * on any image whose direction is not the identity (e.g. Colin27, direction diag(-1,-1,1)).
 *
 * Output 0 (GetJacobianDeterminantImage()): det J by central differences along each index axis; one-sided
 * differences on the first and last voxel of an axis; an axis of length 1 contributes a zero derivative.
 *
 * Digital diffeomorphism (Liu, Chen, Wei, Carass, Prince, "On finite difference Jacobian computation in deformable
 * image registration", IJCV 2024; definitions followed from the authors' reference code, github.com/yihao6/
 * digital_diffeomorphism, jacobian_calculator_torch.py). A voxel v is digitally folded if any of these stencil
 * determinants is <= 0:
 *  - the 2^N corner stencils J_{s_1..s_N}, s_k in {+,-}: column k is the forward difference phi(v+e_k) - phi(v)
 *    (s_k = +) or the backward difference phi(v) - phi(v-e_k) (s_k = -). Each is the signed volume (area) of the
 *    corner tetrahedron (triangle) {v, v+s_1 e_1, ..., v+s_N e_N} relative to its undeformed volume. In 2D these
 *    4 are the paper's complete criterion: the 4 triangles of the two ways of splitting each pixel square.
 *  - in 3D, the two central tetrahedra of the two 5-tetrahedra decompositions of the voxel cubes (the paper's
 *    J*_1 and J*_2): J*_1 has columns phi(v+o) - phi(v) for o = (-1,-1,0), (-1,0,-1), (0,-1,-1) and J*_2 for
 *    o = (1,1,0), (0,1,1), (1,0,1). Together with the 8 corner stencils these are the paper's 10: over the image
 *    every tetrahedron of both 5-tetrahedra decompositions of every voxel cube is tested exactly once.
 * Unlike the paper's code (voxel units, raw determinants: its J* is 2 det J for an affine map), every stencil
 * determinant here is normalised by the undeformed tetrahedron: det(Dphi_s) / det(M O_s) where O_s holds the
 * stencil's index offsets, so that every stencil of an affine map phi(x) = A x + b equals det A. Stencils that
 * would need a voxel outside the image are skipped (the paper instead pads the field by replicating the
 * displacement); along an axis of length 1 the corner stencils use a zero derivative and J* is skipped.
 *
 * Statistics (over the whole image, or over the voxels where the optional mask is non-zero):
 * GetCentralDifferenceFoldedVoxels() (det J <= 0), Get{Minimum,Maximum}JacobianDeterminant(),
 * GetDigitalDiffeomorphismFoldedVoxels(), GetMinimumDigitalDiffeomorphismDeterminant(), GetNonDiffeomorphicVolume()
 * (the paper's NDV in 3D / NDA in 2D, in mm^3 / mm^2: half the total inverted volume of all stencil tetrahedra,
 * since both decompositions are counted) and GetSDLogJacobian(): the population standard deviation of
 * log(clamp(det J + LogJacobianOffset, 1e-9, 1e9)) over the central-difference det J, as Learn2Reg reports SDlogJ
 * (GetMeanLogJacobian() is its mean).
 * Learn2Reg's evaluation script (MDL-UzL/L2R evaluation.py) adds 3 to det J before clamping; the offset defaults to
 * 0 (the plain clamped log), SetLogJacobianOffset(3) reproduces that script.
 *
 * Optional output 1 (GetDigitalDiffeomorphismImage(), only when GenerateDigitalDiffeomorphismImageOn()): per voxel
 * the minimum over its stencil determinants; otherwise output 1 is left unallocated.
 *
 * The whole field is always processed (the statistics are global). Computation is in double whatever the field's
 * component type. A field with a non-finite component fails with an exception.
 *
 * \ingroup FoldFreeRegistration
 */
template <typename TDisplacementField, typename TOutputImage = Image<double, TDisplacementField::ImageDimension>>
class ITK_TEMPLATE_EXPORT DisplacementFieldJacobianAnalysis
  : public ImageToImageFilter<TDisplacementField, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DisplacementFieldJacobianAnalysis);

  using Self = DisplacementFieldJacobianAnalysis;
  using Superclass = ImageToImageFilter<TDisplacementField, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  // clang-format off
  itkNewMacro(Self) // no ';': ITK 5.2's macro ends with one and -Wpedantic rejects the empty declaration
  itkTypeMacro(DisplacementFieldJacobianAnalysis, ImageToImageFilter);
  // clang-format on

  static constexpr unsigned int ImageDimension = TDisplacementField::ImageDimension;
  static_assert(ImageDimension == 2 || ImageDimension == 3,
                "The digital-diffeomorphism criterion is defined for 2D and 3D fields only");

  using DisplacementFieldType = TDisplacementField;
  using DisplacementVectorType = typename DisplacementFieldType::PixelType;
  static_assert(DisplacementVectorType::Dimension == ImageDimension,
                "The displacement vectors must have as many components as the image has dimensions");
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  using OutputImageRegionType = typename OutputImageType::RegionType;
  using MaskImageType = Image<unsigned char, ImageDimension>;
  using IndexType = typename DisplacementFieldType::IndexType;
  using RealType = double;
  using RealVectorType = Vector<RealType, ImageDimension>;
  using MatrixType = Matrix<RealType, ImageDimension, ImageDimension>;

  /** Stencils of the digital-diffeomorphism test: 2^N corner stencils, plus the two central tetrahedra in 3D. */
  static constexpr unsigned int NumberOfCornerStencils = 1u << ImageDimension;
  static constexpr unsigned int NumberOfDigitalDiffeomorphismStencils =
    NumberOfCornerStencils + (ImageDimension == 3 ? 2u : 0u);

  /** Learn2Reg clamps det J to [1e-9, 1e9] before taking the log. */
  static constexpr RealType LogJacobianClampMinimum = 1e-9;
  static constexpr RealType LogJacobianClampMaximum = 1e9;

  /** The field to analyse (same as SetInput). */
  void
  SetDisplacementField(const DisplacementFieldType * field)
  {
    this->SetInput(field);
  }
  const DisplacementFieldType *
  GetDisplacementField() const
  {
    return this->GetInput();
  }

  /** Optional mask restricting the statistics (not the images) to its non-zero voxels; same grid as the field. */
  itkSetInputMacro(MaskImage, MaskImageType);
  itkGetInputMacro(MaskImage, MaskImageType);

  /** Whether output 1 holds the per-voxel minimum over the digital-diffeomorphism stencils (default off). */
  itkSetMacro(GenerateDigitalDiffeomorphismImage, bool);
  itkGetConstMacro(GenerateDigitalDiffeomorphismImage, bool);
  itkBooleanMacro(GenerateDigitalDiffeomorphismImage);

  /** Added to det J before the clamped log of GetSDLogJacobian(); 0 by default, 3 in Learn2Reg's script. */
  itkSetMacro(LogJacobianOffset, RealType);
  itkGetConstMacro(LogJacobianOffset, RealType);

  /** Output 0: the central-difference Jacobian determinant. */
  OutputImageType *
  GetJacobianDeterminantImage()
  {
    return this->GetOutput(0);
  }

  /** Output 1: the minimum over the digital-diffeomorphism stencils (only if GenerateDigitalDiffeomorphismImage). */
  OutputImageType *
  GetDigitalDiffeomorphismImage()
  {
    return this->GetOutput(1);
  }

  /** Statistics of the last Update(). */
  itkGetConstMacro(NumberOfVoxelsInStatistics, SizeValueType);
  itkGetConstMacro(CentralDifferenceFoldedVoxels, SizeValueType);
  itkGetConstMacro(MinimumJacobianDeterminant, RealType);
  itkGetConstMacro(MaximumJacobianDeterminant, RealType);
  itkGetConstMacro(DigitalDiffeomorphismFoldedVoxels, SizeValueType);
  itkGetConstMacro(MinimumDigitalDiffeomorphismDeterminant, RealType);
  itkGetConstMacro(NonDiffeomorphicVolume, RealType);
  itkGetConstMacro(MeanLogJacobian, RealType);
  itkGetConstMacro(SDLogJacobian, RealType);

protected:
  DisplacementFieldJacobianAnalysis();
  ~DisplacementFieldJacobianAnalysis() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  /** The statistics are global: the whole field is read and both outputs are produced whole. */
  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;

  /** Allocates output 1 only when it was asked for. */
  void
  AllocateOutputs() override;

  void
  BeforeThreadedGenerateData() override;
  void
  DynamicThreadedGenerateData(const OutputImageRegionType & outputRegionForThread) override;
  void
  AfterThreadedGenerateData() override;

private:
  /** One stencil made of neighbour offsets o_j (index units, one per column): Dphi_s has columns phi(v+o_j)-phi(v). */
  struct CentralStencil
  {
    std::array<std::array<int, ImageDimension>, ImageDimension> Offsets{};
    /** M O: the undeformed edge vectors of the tetrahedron in physical space, column j = M o_j. */
    MatrixType UndeformedEdges{};
    RealType UndeformedDeterminant{ 0.0 };
  };

  static RealType
  Determinant(const MatrixType & m);

  bool m_GenerateDigitalDiffeomorphismImage{ false };
  RealType m_LogJacobianOffset{ 0.0 };
  SizeValueType m_NumberOfVoxelsInStatistics{ 0 };
  SizeValueType m_CentralDifferenceFoldedVoxels{ 0 };
  RealType m_MinimumJacobianDeterminant{ 0.0 };
  RealType m_MaximumJacobianDeterminant{ 0.0 };
  SizeValueType m_DigitalDiffeomorphismFoldedVoxels{ 0 };
  RealType m_MinimumDigitalDiffeomorphismDeterminant{ 0.0 };
  RealType m_NonDiffeomorphicVolume{ 0.0 };
  RealType m_MeanLogJacobian{ 0.0 };
  RealType m_SDLogJacobian{ 0.0 };

  // Set in BeforeThreadedGenerateData, read by the threads.
  MatrixType m_IndexToPhysical{};
  RealType m_IndexToPhysicalDeterminant{ 0.0 };
  std::vector<CentralStencil> m_CentralStencils{};

  // Accumulated by the threads under m_Mutex.
  std::mutex m_Mutex{};
  SizeValueType m_NonFiniteVoxels{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkDisplacementFieldJacobianAnalysis.hxx"
#endif

#endif
