#ifndef itkFoldoverFreeLandmarkWarpMeshFilter_hxx
#define itkFoldoverFreeLandmarkWarpMeshFilter_hxx

#include "ffInputError.h"

#include <algorithm>
#include <cmath>

namespace itk
{

template <typename TInputMesh, typename TOutputMesh>
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::FoldoverFreeLandmarkWarpMeshFilter()
{
  m_Options.Tolerance = 0.0;
  // r^2 log r, C1 at its centres: the biharmonic kernel's cusp at every landmark bends the map more than the
  // tetrahedra around a landmark can follow linearly (measured: more stalls of the per-tetrahedron check).
  m_Options.Kernel.Type = foldfree::KernelType::ThinPlateSpline;
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::SetSourceLandmarks(const LandmarkContainer & landmarks)
{
  m_SourceLandmarks = landmarks;
  this->Modified();
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::SetTargetLandmarks(const LandmarkContainer & landmarks)
{
  m_TargetLandmarks = landmarks;
  this->Modified();
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::SetOptions(const OptionsType & options)
{
  m_Options = options;
  this->Modified();
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::GenerateData()
{
  const InputMeshType * input = this->GetInput();
  OutputMeshType * output = this->GetOutput();
  if (!input)
  {
    itkExceptionMacro(<< "Missing input mesh");
  }
  if (m_SourceLandmarks.size() != m_TargetLandmarks.size())
  {
    itkExceptionMacro(<< m_SourceLandmarks.size() << " source landmarks but " << m_TargetLandmarks.size()
                      << " target landmarks");
  }
  std::vector<typename InputMeshType::PointIdentifier> identifiers;
  foldfree::TetrahedralMesh mesh = ITKMeshToTetrahedralMesh(input, &identifiers);
  if (mesh.Tetrahedra.rows() == 0)
  {
    itkExceptionMacro(<< "The input mesh has no tetrahedron cells");
  }
  foldfree::PointMatrix<3> source(static_cast<Eigen::Index>(m_SourceLandmarks.size()), 3);
  foldfree::PointMatrix<3> target(static_cast<Eigen::Index>(m_TargetLandmarks.size()), 3);
  for (std::size_t k = 0; k < m_SourceLandmarks.size(); ++k)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      source(Eigen::Index(k), d) = m_SourceLandmarks[k][d];
      target(Eigen::Index(k), d) = m_TargetLandmarks[k][d];
    }
  }

  OptionsType options = m_Options;
  if (!(options.Tolerance > 0.0))
  {
    options.Tolerance = 1e-3 * foldfree::MeanEdgeLength(mesh);
  }
  m_Tolerance = options.Tolerance;
  // Progress: the residual falls from its start to the tolerance, on a log scale (see the image filter).
  double initialResidual = 0.0;
  for (Eigen::Index k = 0; k < source.rows(); ++k)
  {
    initialResidual = std::max(initialResidual, (target.row(k) - source.row(k)).norm());
  }
  const auto userObserver = options.Observer;
  const double tolerance = options.Tolerance;
  options.Observer = [this, userObserver, initialResidual, tolerance](const foldfree::IterationRecord & record)
  {
    if (userObserver)
    {
      userObserver(record);
    }
    this->UpdateProgress(0.95f * float(foldfree::ResidualProgress(initialResidual, record.Residual, tolerance)));
  };

  this->UpdateProgress(0.0f);
  try
  {
    m_Result = foldfree::DeformTetrahedralMesh(mesh, source, target, options);
  }
  catch (const foldfree::InputError & error)
  {
    itkExceptionMacro(<< error.what());
  }

  // No Reserve(): on a map container it would create the identifiers 0..n-1, which need not be the input's.
  auto points = TOutputMesh::PointsContainer::New();
  for (std::size_t k = 0; k < identifiers.size(); ++k)
  {
    typename TOutputMesh::PointType point;
    for (unsigned int d = 0; d < 3; ++d)
    {
      point[d] = static_cast<typename TOutputMesh::CoordRepType>(m_Result.Deformation.Positions(Eigen::Index(k), d));
    }
    points->InsertElement(identifiers[k], point);
  }
  output->SetPoints(points);
  this->CopyInputMeshToOutputMeshPointData();
  this->CopyInputMeshToOutputMeshCellLinks();
  this->CopyInputMeshToOutputMeshCells();
  this->CopyInputMeshToOutputMeshCellData();
  for (unsigned int dimension = 0; dimension < TInputMesh::MaxTopologicalDimension; ++dimension)
  {
    output->SetBoundaryAssignments(dimension, input->GetBoundaryAssignments(dimension));
  }

  m_Transform = TransformType::New();
  OptionsType transformOptions = options;
  transformOptions.Observer = nullptr;
  transformOptions.StepLimiter = nullptr;
  m_Transform->SetOptions(transformOptions);
  m_Transform->SetCompositeMap(m_Result.Deformation.Map);
  this->UpdateProgress(1.0f);
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Landmarks: " << m_SourceLandmarks.size() << "\n";
  os << indent << "Kernel: " << m_Options.Kernel.Describe() << "\n";
  os << indent << "Tolerance: " << m_Options.Tolerance << (m_Options.Tolerance > 0 ? "" : " (1e-3 mean edge length)")
     << "\n";
  os << indent << "SafetyFactor: " << m_Options.SafetyFactor << "\n";
  os << indent << "MaximumIterations: " << m_Options.MaximumIterations << "\n";
  os << indent << "InvertedTetrahedra (last update): " << m_Result.InvertedTetrahedra << "\n";
  os << indent << "MinimumVolumeRatio (last update): " << m_Result.MinimumVolumeRatio << "\n";
}

} // namespace itk

#endif
