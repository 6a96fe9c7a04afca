#include "itkFoldoverFreeLandmarkWarpMeshFilter.h"
#include "itkTetrahedralMeshConversion.h"

#include "ffTetMeshTestSurfaces.h"
#include "ffTetrahedralize.h"

#include "itkCommand.h"
#include "itkDefaultDynamicMeshTraits.h"
#include "itkHexahedronCell.h"
#include "itkTriangleCell.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <type_traits>
#include <vector>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

// Double coordinates and double cell data (itk::Mesh<double, 3> alone would store float coordinates).
using MeshType = itk::Mesh<double, 3, itk::DefaultStaticMeshTraits<double, 3, 3, double, double, double>>;
// ITK's default: float coordinates, int cell data.
using IntMeshType = itk::Mesh<int, 3>;
// Map containers: point identifiers need not be contiguous.
using DynamicMeshType = itk::Mesh<double, 3, itk::DefaultDynamicMeshTraits<double, 3, 3, double, double, double>>;
using FilterType = itk::FoldoverFreeLandmarkWarpMeshFilter<MeshType>;
using PointType = MeshType::PointType;
static_assert(std::is_same_v<PointType, DynamicMeshType::PointType>, "both meshes have double points");

// A ball (region 2) in a shell (region 1).
const TetrahedralMesh &
TwoRegionMesh()
{
  static const TetrahedralMesh mesh = Tetrahedralize(
    { MakeSphere(20.0, Eigen::Vector3d::Zero(), 16, 8), MakeSphere(10.0, Eigen::Vector3d::Zero(), 12, 6) },
    {},
    "spheres");
  return mesh;
}

// A box of side 40 with about a thousand tetrahedra.
const TetrahedralMesh &
BoxMesh()
{
  static const TetrahedralMesh mesh = []
  {
    TetrahedralizationOptions options;
    options.MaximumVolume = 40.0;
    return Tetrahedralize({ MakeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(40.0)) }, options, "box");
  }();
  return mesh;
}

// The eight corners of the cube [10, 30]^3 inside the box, held, and its centre moved by (3, -2, 2.5): a smooth
// bump, far from the corners (17 units) compared with the move (4.4), that a few iterations reach.
void
BoxLandmarks(std::vector<PointType> & fixed, std::vector<PointType> & moving)
{
  for (int k = 0; k < 8; ++k)
  {
    PointType p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = (k >> d) & 1 ? 30.0 : 10.0;
    }
    fixed.push_back(p);
    moving.push_back(p);
  }
  PointType centre;
  centre.Fill(20.0);
  PointType moved = centre;
  moved[0] += 3.0;
  moved[1] -= 2.0;
  moved[2] += 2.5;
  fixed.push_back(centre);
  moving.push_back(moved);
}

// Counts the ProgressEvents of a process object and records its progress at each.
class ProgressCounter : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ProgressCounter);
  using Self = ProgressCounter;
  using Superclass = itk::Command;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self)

    void Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }

  void
  Execute(const itk::Object * caller, const itk::EventObject & event) override
  {
    const auto * process = dynamic_cast<const itk::ProcessObject *>(caller);
    if (process && itk::ProgressEvent().CheckEvent(&event))
    {
      Progress.push_back(process->GetProgress());
    }
  }

  std::vector<float> Progress;

protected:
  ProgressCounter() = default;
};

PointMatrix<3>
ToMatrix(const std::vector<PointType> & points)
{
  PointMatrix<3> matrix(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      matrix(Eigen::Index(k), d) = points[k][d];
    }
  }
  return matrix;
}

// max over the points and axes of |output point - positions row|: the filter's result against the library's.
double
LargestPointDifference(const MeshType * output, const PointMatrix<3> & positions)
{
  double difference = 0.0;
  for (Eigen::Index v = 0; v < positions.rows(); ++v)
  {
    const PointType p = output->GetPoint(static_cast<MeshType::PointIdentifier>(v));
    for (unsigned int d = 0; d < 3; ++d)
    {
      difference = std::max(difference, std::abs(p[d] - positions(v, d)));
    }
  }
  return difference;
}

FoldoverFreeDeformationOptions
BoxOptions()
{
  FoldoverFreeDeformationOptions options;
  options.Tolerance = 1e-3 * MeanEdgeLength(BoxMesh());
  return options;
}
} // namespace

TEST(TetrahedralMeshConversion, RoundTripKeepsPointsTetrahedraAndRegions)
{
  const TetrahedralMesh & mesh = TwoRegionMesh();
  ASSERT_EQ(mesh.Regions.maxCoeff(), 2);
  const MeshType::Pointer itkMesh = itk::TetrahedralMeshToITKMesh<MeshType>(mesh);
  ASSERT_EQ(itkMesh->GetNumberOfPoints(), static_cast<std::size_t>(mesh.Vertices.rows()));
  ASSERT_EQ(itkMesh->GetNumberOfCells(), static_cast<std::size_t>(mesh.Tetrahedra.rows()));
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    const PointType p = itkMesh->GetPoint(static_cast<MeshType::PointIdentifier>(v));
    for (unsigned int d = 0; d < 3; ++d)
    {
      ASSERT_EQ(p[d], mesh.Vertices(v, d));
    }
  }
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    MeshType::CellAutoPointer cell;
    ASSERT_TRUE(itkMesh->GetCell(static_cast<MeshType::CellIdentifier>(t), cell));
    ASSERT_EQ(cell->GetType(), itk::CellGeometryEnum::TETRAHEDRON_CELL);
    unsigned int c = 0;
    for (auto id = cell->PointIdsBegin(); id != cell->PointIdsEnd(); ++id, ++c)
    {
      ASSERT_EQ(*id, static_cast<MeshType::PointIdentifier>(mesh.Tetrahedra(t, c)));
    }
    double region = 0;
    ASSERT_TRUE(itkMesh->GetCellData(static_cast<MeshType::CellIdentifier>(t), &region));
    ASSERT_EQ(region, mesh.Regions(t));
  }

  std::vector<MeshType::PointIdentifier> identifiers;
  const TetrahedralMesh back = itk::ITKMeshToTetrahedralMesh(itkMesh.GetPointer(), &identifiers);
  EXPECT_TRUE(back.Vertices == mesh.Vertices);
  EXPECT_TRUE(back.Tetrahedra == mesh.Tetrahedra);
  ASSERT_EQ(back.Regions.size(), mesh.Regions.size());
  EXPECT_TRUE(back.Regions == mesh.Regions);
  ASSERT_EQ(identifiers.size(), static_cast<std::size_t>(mesh.Vertices.rows()));
  for (std::size_t k = 0; k < identifiers.size(); ++k)
  {
    ASSERT_EQ(identifiers[k], k);
  }
}

TEST(TetrahedralMeshConversion, DefaultMeshHasFloatPointsAndIntegerRegions)
{
  const TetrahedralMesh & mesh = TwoRegionMesh();
  const IntMeshType::Pointer itkMesh = itk::TetrahedralMeshToITKMesh<IntMeshType>(mesh);
  const TetrahedralMesh back = itk::ITKMeshToTetrahedralMesh(itkMesh.GetPointer());
  ASSERT_EQ(back.Vertices.rows(), mesh.Vertices.rows());
  // float coordinates: each vertex rounded to the nearest float.
  EXPECT_TRUE(back.Vertices == mesh.Vertices.cast<float>().cast<double>());
  EXPECT_TRUE(back.Tetrahedra == mesh.Tetrahedra);
  EXPECT_TRUE(back.Regions == mesh.Regions);
}

TEST(TetrahedralMeshConversion, NonContiguousPointIdentifiersAreMappedToRows)
{
  auto itkMesh = DynamicMeshType::New();
  const double corners[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  const DynamicMeshType::PointIdentifier ids[4] = { 40, 10, 30, 20 };
  for (int k = 0; k < 4; ++k)
  {
    itkMesh->SetPoint(ids[k], DynamicMeshType::PointType(corners[k]));
  }
  DynamicMeshType::CellAutoPointer cell;
  cell.TakeOwnership(new itk::TetrahedronCell<DynamicMeshType::CellType>);
  for (int k = 0; k < 4; ++k)
  {
    cell->SetPointId(k, ids[k]);
  }
  itkMesh->SetCell(7, cell);
  std::vector<DynamicMeshType::PointIdentifier> identifiers;
  const TetrahedralMesh mesh = itk::ITKMeshToTetrahedralMesh(itkMesh.GetPointer(), &identifiers);
  ASSERT_EQ(mesh.Vertices.rows(), 4);
  ASSERT_EQ(mesh.Tetrahedra.rows(), 1);
  ASSERT_EQ(identifiers.size(), 4u);
  // Whatever order the container keeps, row r is the point with identifier identifiers[r].
  for (int c = 0; c < 4; ++c)
  {
    const int row = mesh.Tetrahedra(0, c);
    EXPECT_EQ(identifiers[std::size_t(row)], ids[c]);
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(mesh.Vertices(row, d), corners[c][d]);
    }
  }
  EXPECT_DOUBLE_EQ(SignedVolumes(mesh.Vertices, mesh.Tetrahedra)(0), 1.0 / 6.0);
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, MatchesDeformTetrahedralMesh)
{
  const TetrahedralMesh & mesh = BoxMesh();
  const MeshType::Pointer input = itk::TetrahedralMeshToITKMesh<MeshType>(mesh);
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  const FoldoverFreeDeformationOptions options = BoxOptions();

  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetOptions(options);
  const auto counter = ProgressCounter::New();
  filter->AddObserver(itk::ProgressEvent(), counter);
  ASSERT_NO_THROW(filter->Update());
  const MeshType * output = filter->GetOutput();

  const TetrahedralMeshDeformationResult reference =
    DeformTetrahedralMesh(mesh, ToMatrix(fixed), ToMatrix(moving), options);
  ASSERT_EQ(output->GetNumberOfPoints(), static_cast<std::size_t>(mesh.Vertices.rows()));
  EXPECT_LE(LargestPointDifference(output, reference.Deformation.Positions), 1e-12);
  EXPECT_GT((reference.Deformation.Positions - mesh.Vertices).cwiseAbs().maxCoeff(), 1.0) << "nothing moved";

  // Cells and cell data are the input's.
  ASSERT_EQ(output->GetNumberOfCells(), input->GetNumberOfCells());
  const TetrahedralMesh outputMesh = itk::ITKMeshToTetrahedralMesh(output);
  EXPECT_TRUE(outputMesh.Tetrahedra == mesh.Tetrahedra);
  EXPECT_TRUE(outputMesh.Regions.size() == mesh.Tetrahedra.rows() && (outputMesh.Regions.array() == 1).all());

  const auto & result = filter->GetResult();
  EXPECT_EQ(result.InvertedTetrahedra, 0);
  EXPECT_GT(result.MinimumVolumeRatio, 0.0);
  EXPECT_TRUE(result.Deformation.Converged) << result.Deformation.StopReason;
  EXPECT_EQ(result.Deformation.Iterations.size(), reference.Deformation.Iterations.size());
  EXPECT_GT(SignedVolumes(outputMesh.Vertices, outputMesh.Tetrahedra).minCoeff(), 0.0);
  EXPECT_EQ(filter->GetTolerance(), options.Tolerance);

  FilterType::TransformType * transform = filter->GetModifiableTransform();
  ASSERT_NE(transform, nullptr);
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    EXPECT_LT(transform->TransformPoint(fixed[k]).EuclideanDistanceTo(moving[k]), options.Tolerance) << k;
  }
  // The transform maps the input's points onto the output's.
  for (MeshType::PointIdentifier v = 0; v < input->GetNumberOfPoints(); v += 97)
  {
    EXPECT_LT(transform->TransformPoint(input->GetPoint(v)).EuclideanDistanceTo(output->GetPoint(v)), 1e-9) << v;
  }

  // Progress: at the start, after each iteration and at the end, from 0 to 1, never backwards.
  const std::vector<float> & progress = counter->Progress;
  EXPECT_GE(progress.size(), result.Deformation.Iterations.size() + 2) << progress.size() << " progress events";
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front(), 0.0f);
  EXPECT_EQ(progress.back(), 1.0f);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  // The const interface is enough to read everything back.
  const FilterType & constFilter = *filter;
  EXPECT_EQ(constFilter.GetFixedLandmarks().size(), fixed.size());
  EXPECT_EQ(constFilter.GetMovingLandmarks().size(), moving.size());
  EXPECT_EQ(constFilter.GetTransform(), transform);

  // PrintSelf shows the landmarks, the options, the last result and the transform.
  std::ostringstream printed;
  filter->Print(printed);
  for (const char * expected : { "FixedLandmarks: 9",
                                 "MovingLandmarks: 9",
                                 "Kernel: ",
                                 "SafetyFactor: 0.9",
                                 "RerouteCrossingPaths: On",
                                 "converged yes",
                                 "InvertedTetrahedra: 0",
                                 "Transform: FoldoverFreeRBFTransform" })
  {
    EXPECT_NE(printed.str().find(expected), std::string::npos) << expected << " in\n" << printed.str();
  }
}

// Before 0.2 the landmarks were "source" and "target"; those setters and getters stay for one release as deprecated
// aliases of the fixed and moving ones, and must give the same deformation.
TEST(FoldoverFreeLandmarkWarpMeshFilter, DeprecatedSourceTargetSpellingsForwardToFixedMoving)
{
  const MeshType::Pointer input = itk::TetrahedralMeshToITKMesh<MeshType>(BoxMesh());
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);

  auto current = FilterType::New();
  current->SetInput(input);
  current->SetFixedLandmarks(fixed);
  current->SetMovingLandmarks(moving);
  current->SetOptions(BoxOptions());
  ASSERT_NO_THROW(current->Update());

  auto deprecated = FilterType::New();
  deprecated->SetInput(input);
  deprecated->SetOptions(BoxOptions());
  const itk::ModifiedTimeType before = deprecated->GetMTime();
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  deprecated->SetSourceLandmarks(fixed);
  deprecated->SetTargetLandmarks(moving);
  const std::vector<PointType> & source = deprecated->GetSourceLandmarks();
  const std::vector<PointType> & target = deprecated->GetTargetLandmarks();
#pragma GCC diagnostic pop
  EXPECT_GT(deprecated->GetMTime(), before) << "the deprecated setters must mark the filter modified";
  // The old getters return the very containers the new ones do.
  EXPECT_EQ(&source, &deprecated->GetFixedLandmarks());
  EXPECT_EQ(&target, &deprecated->GetMovingLandmarks());
  EXPECT_EQ(deprecated->GetFixedLandmarks(), fixed);
  EXPECT_EQ(deprecated->GetMovingLandmarks(), moving);
  ASSERT_NO_THROW(deprecated->Update());

  // Same inputs, same deterministic iteration: the same points.
  const MeshType * expected = current->GetOutput();
  const MeshType * output = deprecated->GetOutput();
  ASSERT_EQ(output->GetNumberOfPoints(), expected->GetNumberOfPoints());
  PointMatrix<3> expectedPositions(static_cast<Eigen::Index>(expected->GetNumberOfPoints()), 3);
  for (Eigen::Index v = 0; v < expectedPositions.rows(); ++v)
  {
    const PointType p = expected->GetPoint(static_cast<MeshType::PointIdentifier>(v));
    for (unsigned int d = 0; d < 3; ++d)
    {
      expectedPositions(v, d) = p[d];
    }
  }
  EXPECT_GT((expectedPositions - BoxMesh().Vertices).cwiseAbs().maxCoeff(), 1.0) << "nothing moved";
  EXPECT_EQ(LargestPointDifference(output, expectedPositions), 0.0);
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, DefaultToleranceIsAThousandthOfTheMeanEdge)
{
  auto filter = FilterType::New();
  filter->SetInput(itk::TetrahedralMeshToITKMesh<MeshType>(BoxMesh()));
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->Update();
  EXPECT_DOUBLE_EQ(filter->GetTolerance(), 1e-3 * MeanEdgeLength(BoxMesh()));
  EXPECT_LT(filter->GetResult().Deformation.Residual, filter->GetTolerance());
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, CarriesTriangleCellsAlong)
{
  const TetrahedralMesh & mesh = BoxMesh();
  const MeshType::Pointer input = itk::TetrahedralMeshToITKMesh<MeshType>(mesh);
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const auto first = static_cast<MeshType::CellIdentifier>(mesh.Tetrahedra.rows());
  for (Eigen::Index t = 0; t < boundary.Triangles.rows(); ++t)
  {
    MeshType::CellAutoPointer cell;
    cell.TakeOwnership(new itk::TriangleCell<MeshType::CellType>);
    for (int c = 0; c < 3; ++c)
    {
      cell->SetPointId(c, static_cast<MeshType::PointIdentifier>(boundary.Triangles(t, c)));
    }
    input->SetCell(first + static_cast<MeshType::CellIdentifier>(t), cell);
  }
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetOptions(BoxOptions());
  ASSERT_NO_THROW(filter->Update());
  const MeshType * output = filter->GetOutput();
  ASSERT_EQ(output->GetNumberOfCells(), input->GetNumberOfCells());
  for (Eigen::Index t = 0; t < boundary.Triangles.rows(); ++t)
  {
    MeshType::CellAutoPointer cell;
    ASSERT_TRUE(output->GetCell(first + static_cast<MeshType::CellIdentifier>(t), cell));
    ASSERT_EQ(cell->GetType(), itk::CellGeometryEnum::TRIANGLE_CELL);
    unsigned int c = 0;
    for (auto id = cell->PointIdsBegin(); id != cell->PointIdsEnd(); ++id, ++c)
    {
      ASSERT_EQ(*id, static_cast<MeshType::PointIdentifier>(boundary.Triangles(t, c)));
    }
  }
  // The triangles change nothing: the same deformation as without them.
  const TetrahedralMeshDeformationResult reference =
    DeformTetrahedralMesh(mesh, ToMatrix(fixed), ToMatrix(moving), BoxOptions());
  EXPECT_LE(LargestPointDifference(output, reference.Deformation.Positions), 1e-12);
  EXPECT_EQ(filter->GetResult().InvertedTetrahedra, 0);
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, KeepsNonContiguousPointIdentifiers)
{
  // The box mesh with every point identifier multiplied by 3 (map containers).
  const TetrahedralMesh & mesh = BoxMesh();
  auto input = DynamicMeshType::New();
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    DynamicMeshType::PointType p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = mesh.Vertices(v, d);
    }
    input->SetPoint(static_cast<DynamicMeshType::PointIdentifier>(3 * v), p);
  }
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    DynamicMeshType::CellAutoPointer cell;
    cell.TakeOwnership(new itk::TetrahedronCell<DynamicMeshType::CellType>);
    for (int c = 0; c < 4; ++c)
    {
      cell->SetPointId(c, static_cast<DynamicMeshType::PointIdentifier>(3 * mesh.Tetrahedra(t, c)));
    }
    input->SetCell(static_cast<DynamicMeshType::CellIdentifier>(t), cell);
  }
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  auto filter = itk::FoldoverFreeLandmarkWarpMeshFilter<DynamicMeshType>::New();
  filter->SetInput(input);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetOptions(BoxOptions());
  ASSERT_NO_THROW(filter->Update());
  const DynamicMeshType * output = filter->GetOutput();
  // The output has the input's points, under the input's identifiers, and no others.
  EXPECT_EQ(output->GetNumberOfPoints(), input->GetNumberOfPoints());
  const TetrahedralMeshDeformationResult reference =
    DeformTetrahedralMesh(mesh, ToMatrix(fixed), ToMatrix(moving), BoxOptions());
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    DynamicMeshType::PointType p;
    ASSERT_TRUE(output->GetPoint(static_cast<DynamicMeshType::PointIdentifier>(3 * v), &p)) << v;
    for (unsigned int d = 0; d < 3; ++d)
    {
      ASSERT_NEAR(p[d], reference.Deformation.Positions(v, d), 1e-12) << v;
    }
  }
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, RejectsMismatchedLandmarkCounts)
{
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  moving.pop_back();
  auto filter = FilterType::New();
  filter->SetInput(itk::TetrahedralMeshToITKMesh<MeshType>(BoxMesh()));
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  try
  {
    filter->Update();
    ADD_FAILURE() << "8 moving landmarks for 9 fixed ones were accepted";
  }
  catch (const itk::ExceptionObject & error)
  {
    // ITK's vocabulary, both counts.
    const std::string message = error.GetDescription();
    EXPECT_NE(message.find("9 fixed landmarks but 8 moving landmarks"), std::string::npos) << message;
  }
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, RejectsCoincidentLandmarksWithAnITKException)
{
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  fixed[3] = fixed[5];
  auto filter = FilterType::New();
  filter->SetInput(itk::TetrahedralMeshToITKMesh<MeshType>(BoxMesh()));
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, RejectsAHexahedronCell)
{
  const MeshType::Pointer input = itk::TetrahedralMeshToITKMesh<MeshType>(BoxMesh());
  MeshType::CellAutoPointer cell;
  cell.TakeOwnership(new itk::HexahedronCell<MeshType::CellType>);
  for (unsigned int c = 0; c < 8; ++c)
  {
    cell->SetPointId(c, c);
  }
  const auto hexahedron = static_cast<MeshType::CellIdentifier>(BoxMesh().Tetrahedra.rows());
  input->SetCell(hexahedron, cell);
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  try
  {
    filter->Update();
    ADD_FAILURE() << "a hexahedron cell was accepted";
  }
  catch (const itk::ExceptionObject & error)
  {
    const std::string message = error.GetDescription();
    EXPECT_NE(message.find(std::to_string(hexahedron)), std::string::npos) << message;
    EXPECT_NE(message.find("not a tetrahedron"), std::string::npos) << message;
  }
}

TEST(FoldoverFreeLandmarkWarpMeshFilter, RejectsAMeshWithoutTetrahedra)
{
  auto input = MeshType::New();
  const TriangleSurface box = MakeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0));
  for (Eigen::Index v = 0; v < box.Vertices.rows(); ++v)
  {
    input->SetPoint(static_cast<MeshType::PointIdentifier>(v), PointType(box.Vertices.row(v).data()));
  }
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  BoxLandmarks(fixed, moving);
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
