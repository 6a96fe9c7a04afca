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
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::SetFixedLandmarks(const LandmarkContainer & landmarks)
{
  m_FixedLandmarks = landmarks;
  this->Modified();
}

template <typename TInputMesh, typename TOutputMesh>
void
FoldoverFreeLandmarkWarpMeshFilter<TInputMesh, TOutputMesh>::SetMovingLandmarks(const LandmarkContainer & landmarks)
{
  m_MovingLandmarks = landmarks;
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
  if (m_FixedLandmarks.size() != m_MovingLandmarks.size())
  {
    itkExceptionMacro(<< m_FixedLandmarks.size() << " fixed landmarks but " << m_MovingLandmarks.size()
                      << " moving landmarks");
  }
  std::vector<typename InputMeshType::PointIdentifier> identifiers;
  foldfree::TetrahedralMesh mesh = ITKMeshToTetrahedralMesh(input, &identifiers);
  if (mesh.Tetrahedra.rows() == 0)
  {
    itkExceptionMacro(<< "The input mesh has no tetrahedron cells");
  }
  // DeformTetrahedralMesh's source and target are ITK's fixed and moving landmarks.
  foldfree::PointMatrix<3> fixed(static_cast<Eigen::Index>(m_FixedLandmarks.size()), 3);
  foldfree::PointMatrix<3> moving(static_cast<Eigen::Index>(m_MovingLandmarks.size()), 3);
  for (std::size_t k = 0; k < m_FixedLandmarks.size(); ++k)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      fixed(Eigen::Index(k), d) = m_FixedLandmarks[k][d];
      moving(Eigen::Index(k), d) = m_MovingLandmarks[k][d];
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
  for (Eigen::Index k = 0; k < fixed.rows(); ++k)
  {
    initialResidual = std::max(initialResidual, (moving.row(k) - fixed.row(k)).norm());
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
    m_Result = foldfree::DeformTetrahedralMesh(mesh, fixed, moving, options);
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
  os << indent << "FixedLandmarks: " << m_FixedLandmarks.size() << "\n";
  os << indent << "MovingLandmarks: " << m_MovingLandmarks.size() << "\n";
  os << indent << "Options:\n";
  const Indent next = indent.GetNextIndent();
  os << next << "Kernel: " << m_Options.Kernel.Describe() << "\n";
  os << next << "Tolerance: " << m_Options.Tolerance << (m_Options.Tolerance > 0 ? "" : " (1e-3 mean edge length)")
     << "\n";
  os << next << "SafetyFactor: " << m_Options.SafetyFactor << "\n";
  os << next << "MaximumIterations: " << m_Options.MaximumIterations << "\n";
  os << next << "RerouteCrossingPaths: " << (m_Options.RerouteCrossingPaths ? "On" : "Off") << " (crossing fraction "
     << m_Options.CrossingFraction << ")\n";
  os << next << "Stall: step length " << m_Options.StallStepLength << " for " << m_Options.StallIterations
     << " iterations\n";
  os << next << "StepLimiter: " << (m_Options.StepLimiter ? "set" : "(none)") << "\n";
  os << next << "Observer: " << (m_Options.Observer ? "set" : "(none)") << "\n";
  os << indent << "Tolerance (last update): " << m_Tolerance << "\n";
  const auto & deformation = m_Result.Deformation;
  os << indent << "Result (last update): " << deformation.Iterations.size() << " iterations, converged "
     << (deformation.Converged ? "yes" : "no") << ", residual " << deformation.Residual << ", rerouted pairs "
     << deformation.ReroutedPairs << (deformation.StopReason.empty() ? "" : " (" + deformation.StopReason + ")")
     << "\n";
  os << next << "InvertedTetrahedra: " << m_Result.InvertedTetrahedra << "\n";
  os << next << "VolumeRatio: min " << m_Result.MinimumVolumeRatio << ", max " << m_Result.MaximumVolumeRatio
     << " over " << m_Result.VolumeRatios.size() << " tetrahedra\n";
  os << next << "Per-tetrahedron check: " << m_Result.LimitedSteps << " limited steps, " << m_Result.Halvings
     << " halvings\n";
  os << indent << "Transform: ";
  if (m_Transform)
  {
    os << m_Transform->GetNameOfClass() << " (" << m_Transform.GetPointer() << ")\n";
  }
  else
  {
    os << "(none)\n";
  }
}

} // namespace itk

#endif
