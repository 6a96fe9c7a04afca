#ifndef itkFoldoverFreeLandmarkWarpMeshFilter_h
#define itkFoldoverFreeLandmarkWarpMeshFilter_h

#include "ffTetrahedralMeshDeformation.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkMeshToMeshFilter.h"
#include "itkTetrahedralMeshConversion.h"

#include <vector>

namespace itk
{

/** \class FoldoverFreeLandmarkWarpMeshFilter
 * \brief Moves the points of a tetrahedral itk::Mesh so that each fixed landmark lands on its moving landmark,
 * without inverting any tetrahedron: ITK's TransformMeshFilter, with the transform built from the landmarks by the
 * iterative foldover-free RBF deformation (thesis Ch. 4) and the per-tetrahedron check (DESIGN.md "Meshes").
 *
 * ITK's registration vocabulary, as in FoldoverFreeLandmarkWarpImageFilter: the map T goes from the fixed space to
 * the moving space, T(fixed landmark k) = moving landmark k. The input mesh lives in the fixed space, and the output
 * is the mesh mapped by T into the moving space (TransformMeshFilter's output(p) = T(p)): the fixed landmarks are
 * where a point is, the moving landmarks where it must go. Landmarks may be mesh points or any points. The output
 * shares the input's cells, cell data and point data; only the points move. After Update(), GetResult() holds the
 * per-tetrahedron volume ratios, the iterations and the residual, and GetTransform() the map itself (to apply to
 * other fixed-space points, or to save with foldfree::WriteCompositeMap()).
 *
 * SetSourceLandmarks/SetTargetLandmarks (and their getters) are the deprecated spellings of SetFixedLandmarks/
 * SetMovingLandmarks, kept for one release; they will be removed after 0.2.
 *
 * Cells other than tetrahedra of dimension < 3 (boundary triangles, lines, vertices) are carried along; other 3-D
 * cells are refused.
 * \ingroup FoldFreeTetMesh
 */
template <typename TInputMesh, typename TOutputMesh = TInputMesh>
class ITK_TEMPLATE_EXPORT FoldoverFreeLandmarkWarpMeshFilter : public MeshToMeshFilter<TInputMesh, TOutputMesh>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(FoldoverFreeLandmarkWarpMeshFilter);

  using Self = FoldoverFreeLandmarkWarpMeshFilter;
  using Superclass = MeshToMeshFilter<TInputMesh, TOutputMesh>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  // ITK 5.2's itkNewMacro ends with a semicolon of its own.
  itkNewMacro(Self) itkTypeMacro(FoldoverFreeLandmarkWarpMeshFilter, MeshToMeshFilter);

  static_assert(TInputMesh::PointDimension == 3 && TOutputMesh::PointDimension == 3,
                "FoldoverFreeLandmarkWarpMeshFilter warps 3-D tetrahedral meshes");

  using InputMeshType = TInputMesh;
  using OutputMeshType = TOutputMesh;
  using PointType = typename TInputMesh::PointType;
  using LandmarkContainer = std::vector<PointType>;
  using OptionsType = foldfree::FoldoverFreeDeformationOptions;
  using ResultType = foldfree::TetrahedralMeshDeformationResult;
  using TransformType = FoldoverFreeRBFTransform<double, 3>;

  /** Landmarks in the fixed space, where the mesh is (#L points), and where each must go in the moving space (#L
   * points, in the same order). */
  void
  SetFixedLandmarks(const LandmarkContainer & landmarks);
  void
  SetMovingLandmarks(const LandmarkContainer & landmarks);
  const LandmarkContainer &
  GetFixedLandmarks() const
  {
    return m_FixedLandmarks;
  }
  const LandmarkContainer &
  GetMovingLandmarks() const
  {
    return m_MovingLandmarks;
  }

  /** Deprecated spellings (source = fixed, target = moving), kept for one release. */
  [[deprecated("use SetFixedLandmarks (ITK's Fixed/Moving vocabulary); removed after 0.2")]] void
  SetSourceLandmarks(const LandmarkContainer & landmarks)
  {
    this->SetFixedLandmarks(landmarks);
  }
  [[deprecated("use SetMovingLandmarks (ITK's Fixed/Moving vocabulary); removed after 0.2")]] void
  SetTargetLandmarks(const LandmarkContainer & landmarks)
  {
    this->SetMovingLandmarks(landmarks);
  }
  [[deprecated("use GetFixedLandmarks (ITK's Fixed/Moving vocabulary); removed after 0.2")]] const LandmarkContainer &
  GetSourceLandmarks() const
  {
    return m_FixedLandmarks;
  }
  [[deprecated("use GetMovingLandmarks (ITK's Fixed/Moving vocabulary); removed after 0.2")]] const LandmarkContainer &
  GetTargetLandmarks() const
  {
    return m_MovingLandmarks;
  }

  /** Kernel (default: thin-plate spline r^2 log r), safety factor, iteration limit, rerouting, observer, an extra
   * step limiter. A Tolerance <= 0 (the default) means 1e-3 of the mesh's mean edge length. */
  void
  SetOptions(const OptionsType & options);
  const OptionsType &
  GetOptions() const
  {
    return m_Options;
  }

  /** What the last Update() produced. */
  const ResultType &
  GetResult() const
  {
    return m_Result;
  }
  itkGetConstMacro(Tolerance, double);
  /** The composite map of the last Update(). */
  itkGetModifiableObjectMacro(Transform, TransformType);

protected:
  FoldoverFreeLandmarkWarpMeshFilter();
  ~FoldoverFreeLandmarkWarpMeshFilter() override = default;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  LandmarkContainer m_FixedLandmarks;
  LandmarkContainer m_MovingLandmarks;
  OptionsType m_Options;
  ResultType m_Result;
  double m_Tolerance{ 0.0 };
  typename TransformType::Pointer m_Transform;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkFoldoverFreeLandmarkWarpMeshFilter.hxx"
#endif

#endif
