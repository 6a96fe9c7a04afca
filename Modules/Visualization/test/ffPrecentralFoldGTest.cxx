// Thesis Sec. 4.4.1, Fig. 4-5 on real data: the Precentral_L region of the AAL atlas (Debian mricron-data), its
// boundary pushed outward by landmarks, warped with nearest-neighbour interpolation by ITK's one-shot thin-plate
// spline and by this project's foldover-free map. Marching cubes of a label map cannot self-intersect, so a fold of
// the map shows in the warped label map as a change of topology (the fold reads the same stretch of the atlas two or
// three times); and the unwarped surface, its vertices moved by the map, self-intersects where the map folds. The
// second test compares the thesis's own one-shot method, a B-spline free-form deformation, on a single pushed point.
#include "ffScalarVolumeFromImage.h"
#include "ffSurfaceChecks.h"
#include "ffSurfaceRendering.h"
#include "ffVolumeSurface.h"

#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffTestingHelpers.h"

#include "itkBSplineTransform.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkResampleImageFilter.h"
#include "itkThinPlateSplineKernelTransform.h"
#include "itkTransformToDisplacementFieldFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

namespace
{
constexpr unsigned int Dimension = 3;
using LabelImageType = itk::Image<unsigned char, Dimension>;
using PointType = LabelImageType::PointType;
using VectorType = PointType::VectorType;
using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<LabelImageType, LabelImageType, float>;
using FieldType = FilterType::DisplacementFieldType;
using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType>;
using TPSType = itk::ThinPlateSplineKernelTransform<double, Dimension>;
using BSplineType = itk::BSplineTransform<double, Dimension, 3>;

// aal.nii.txt: image value 1 is Precentral_L (AAL code 2001).
constexpr unsigned char PrecentralL = 1;

// An image as a foldfree::ScalarVolume: same grid, origin at the first buffered index, values in buffer order.

foldfree::SurfaceCheckReport
CheckLabelSurface(const LabelImageType * image, const char * name)
{
  const foldfree::TriangleSurface surface =
    foldfree::ExtractLabelSurface(foldfree::ScalarVolumeFromImage(image), PrecentralL);
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(surface);
  std::size_t voxels = 0;
  for (itk::ImageRegionConstIterator<LabelImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    voxels += it.Get() == PrecentralL;
  }
  Eigen::VectorXi components;
  const int count = foldfree::TriangleComponents(surface, components);
  std::vector<int> sizes(static_cast<std::size_t>(count), 0);
  for (Eigen::Index t = 0; t < components.size(); ++t)
  {
    ++sizes[std::size_t(components[t])];
  }
  std::cout << name << " component triangles:";
  for (int n : sizes)
  {
    std::cout << " " << n;
  }
  std::cout << "\n";
  std::cout << name << ": " << voxels << " voxels, " << report.Triangles << " triangles, " << report.Components
            << " components, chi " << report.EulerCharacteristic << ", " << report.NonManifoldEdges
            << " non-manifold edges, " << report.SelfIntersectingPairs << " self-intersecting pairs\n";
  return report;
}

// The surface with every vertex moved by `transform` (connectivity unchanged, so only self-intersections can
// show a fold of the map).
template <typename TTransform>
foldfree::TriangleSurface
WarpVertices(const foldfree::TriangleSurface & surface, const TTransform & transform)
{
  foldfree::TriangleSurface warped = surface;
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    PointType x;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      x[d] = surface.Vertices(v, d);
    }
    const auto y = transform.TransformPoint(x);
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      warped.Vertices(v, d) = y[d];
    }
  }
  return warped;
}

// The atlas cropped to the bounding box of Precentral_L padded by `padding` mm (1 mm voxels), index from 0.
LabelImageType::Pointer
ReadCroppedPrecentral(double padding)
{
  auto reader = itk::ImageFileReader<LabelImageType>::New();
  reader->SetFileName(foldfree::testing::PackageFile("mricron-data", "aal.nii.gz"));
  reader->Update();
  const LabelImageType * atlas = reader->GetOutput();
  const auto whole = atlas->GetLargestPossibleRegion();
  LabelImageType::IndexType lower;
  LabelImageType::IndexType upper;
  lower.Fill(std::numeric_limits<itk::IndexValueType>::max());
  upper.Fill(std::numeric_limits<itk::IndexValueType>::min());
  for (itk::ImageRegionConstIteratorWithIndex<LabelImageType> it(atlas, whole); !it.IsAtEnd(); ++it)
  {
    if (it.Get() == PrecentralL)
    {
      for (unsigned int d = 0; d < Dimension; ++d)
      {
        lower[d] = std::min(lower[d], it.GetIndex()[d]);
        upper[d] = std::max(upper[d], it.GetIndex()[d]);
      }
    }
  }
  LabelImageType::RegionType box;
  for (unsigned int d = 0; d < Dimension; ++d)
  {
    const auto pad = static_cast<itk::IndexValueType>(std::ceil(padding / atlas->GetSpacing()[d]));
    lower[d] = std::max(lower[d] - pad, whole.GetIndex()[d]);
    upper[d] = std::min(upper[d] + pad, whole.GetUpperIndex()[d]);
    box.SetIndex(d, lower[d]);
    box.SetSize(d, static_cast<itk::SizeValueType>(upper[d] - lower[d] + 1));
  }
  auto crop = itk::RegionOfInterestImageFilter<LabelImageType, LabelImageType>::New();
  crop->SetInput(atlas);
  crop->SetRegionOfInterest(box);
  crop->Update();
  LabelImageType::Pointer cropped = crop->GetOutput();
  cropped->DisconnectPipeline();
  return cropped;
}

struct Landmarks
{
  // Output-space (fixed) positions: where the boundary points are pushed to.
  std::vector<PointType> Fixed;
  // Moving-space positions: the original boundary points (and the pins, fixed = moving).
  std::vector<PointType> Moving;
};

// The outer (lateral, +x in LPS is left) boundary point of Precentral_L in the axial slice nearest `z`: the face
// centre beyond the most lateral label voxel of that slice.
PointType
LateralBoundaryPoint(const LabelImageType * image, double z)
{
  PointType best;
  best.Fill(0.0);
  double bestX = -std::numeric_limits<double>::infinity();
  for (itk::ImageRegionConstIteratorWithIndex<LabelImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get() != PrecentralL)
    {
      continue;
    }
    PointType x;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (std::abs(x[2] - z) < 0.5 && x[0] > bestX)
    {
      bestX = x[0];
      best = x;
    }
  }
  best[0] += 0.5 * image->GetSpacing()[0];
  return best;
}

// The classic folding free-form deformation (Rueckert et al. 1999; thesis Sec. 4.4.1): a cubic B-spline transform
// on a control grid of about `gridSpacing` mm over the image's voxel centres, all coefficients 0 except at the control
// point nearest `at`, set so that T(at) = at - push exactly. ITK maps output points to input points, so the resampled
// output shows the content of at - push at `at`.
BSplineType::Pointer
SingleControlPointFFD(const LabelImageType * image, double gridSpacing, const PointType & at, const VectorType & push)
{
  const auto region = image->GetLargestPossibleRegion();
  BSplineType::PhysicalDimensionsType dimensions;
  BSplineType::MeshSizeType mesh;
  for (unsigned int d = 0; d < Dimension; ++d)
  {
    dimensions[d] = double(region.GetSize()[d] - 1) * image->GetSpacing()[d];
    mesh[d] = std::max<itk::SizeValueType>(1, itk::SizeValueType(std::lround(dimensions[d] / gridSpacing)));
  }
  PointType origin;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), origin);
  auto ffd = BSplineType::New();
  ffd->SetTransformDomainOrigin(origin);
  ffd->SetTransformDomainDirection(image->GetDirection());
  ffd->SetTransformDomainPhysicalDimensions(dimensions);
  ffd->SetTransformDomainMeshSize(mesh);
  const auto * coefficients = ffd->GetCoefficientImages()[0].GetPointer();
  const auto node = coefficients->TransformPhysicalPointToIndex(at);
  const auto offset = static_cast<std::size_t>(coefficients->ComputeOffset(node));
  const std::size_t perDimension = ffd->GetNumberOfParametersPerDimension();
  // The node's weight at `at` (the tensor-product B-spline value), from a unit coefficient.
  BSplineType::ParametersType parameters(ffd->GetNumberOfParameters());
  parameters.Fill(0.0);
  parameters[offset] = 1.0;
  ffd->SetParametersByValue(parameters);
  const double weight = ffd->TransformPoint(at)[0] - at[0];
  for (unsigned int d = 0; d < Dimension; ++d)
  {
    parameters[offset + d * perDimension] = -push[d] / weight;
  }
  ffd->SetParametersByValue(parameters);
  return ffd;
}

// Per-vertex det J: `jacobian` (on the output grid) trilinearly sampled at the surface's vertices.
template <typename TImage>
foldfree::RenderedSurface
ColouredByJacobian(const foldfree::TriangleSurface & surface, const TImage * jacobian)
{
  foldfree::RenderedSurface rendered;
  rendered.Surface = surface;
  rendered.Scalars = foldfree::SampleVolume(foldfree::ScalarVolumeFromImage(jacobian), surface.Vertices, 1.0);
  return rendered;
}
/** The foldover-free warp of `labels` onto `landmarks` with nearest-neighbour sampling, the label surface of the
 * result and a central-difference analysis of its field; the numbers are printed. */
struct FoldFreeLabelWarp
{
  FilterType::Pointer Filter;
  foldfree::SurfaceCheckReport Surface;
  AnalysisType::Pointer Analysis;
};

FoldFreeLabelWarp
WarpLabelsFoldoverFree(const LabelImageType * labels, const Landmarks & landmarks)
{
  FoldFreeLabelWarp warp;
  warp.Filter = FilterType::New();
  warp.Filter->SetMovingImage(labels);
  warp.Filter->SetFixedLandmarks(landmarks.Fixed);
  warp.Filter->SetMovingLandmarks(landmarks.Moving);
  warp.Filter->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<LabelImageType, double>::New());
  warp.Filter->Update();
  warp.Surface = CheckLabelSurface(warp.Filter->GetOutput(), "FoldFree");
  warp.Analysis = AnalysisType::New();
  warp.Analysis->SetDisplacementField(warp.Filter->GetDisplacementField());
  warp.Analysis->Update();
  std::cout << "FoldFree: converged " << warp.Filter->GetConverged() << ", " << warp.Filter->GetIterations().size()
            << " iterations, residual " << warp.Filter->GetResidual() << ", " << warp.Filter->GetFoldedVoxels()
            << " folded voxels, min det J " << warp.Filter->GetMinimumJacobianDeterminant() << " (central differences "
            << warp.Analysis->GetCentralDifferenceFoldedVoxels() << " folded, min "
            << warp.Analysis->GetMinimumJacobianDeterminant() << ")\n";
  return warp;
}

/** What holds of the foldover-free warp in every case here: converged, no voxel folded (analytically and by
 * central differences), every landmark within 1e-3 mm, the unwarped surface's vertices moved without
 * self-intersection, and a closed label surface. */
void
ExpectFoldoverFree(const FoldFreeLabelWarp & warp,
                   const Landmarks & landmarks,
                   const foldfree::SurfaceCheckReport & movedVertices)
{
  ASSERT_TRUE(warp.Filter->GetConverged()) << warp.Filter->GetStopReason();
  EXPECT_EQ(warp.Filter->GetFoldedVoxels(), 0u);
  EXPECT_GT(warp.Filter->GetMinimumJacobianDeterminant(), 0.0);
  EXPECT_EQ(warp.Analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_EQ(movedVertices.SelfIntersectingPairs, 0);
  for (std::size_t k = 0; k < landmarks.Fixed.size(); ++k)
  {
    EXPECT_LT(warp.Filter->GetTransform()->TransformPoint(landmarks.Fixed[k]).EuclideanDistanceTo(landmarks.Moving[k]),
              1e-3)
      << "landmark " << k;
  }
  EXPECT_TRUE(warp.Surface.Closed);
}


} // namespace

TEST(PrecentralFold, ThinPlateSplineFoldsTheSurfaceFoldoverFreeMapDoesNot)
{
  if (foldfree::testing::PackageFile("mricron-data", "aal.nii.gz").empty())
  {
    GTEST_SKIP() << "Debian package mricron-data (aal.nii.gz) is not installed";
  }
  const auto start = std::chrono::steady_clock::now();
  const LabelImageType::Pointer labels = ReadCroppedPrecentral(15.0);
  std::cout << "cropped grid " << labels->GetLargestPossibleRegion().GetSize() << ", origin " << labels->GetOrigin()
            << "\n";
  const foldfree::SurfaceCheckReport original = CheckLabelSurface(labels, "unwarped");

  // Two lateral boundary points (+x in LPS is left, outward for the left hemisphere's convexity) 8 mm apart in z,
  // each pushed 3 mm out beyond the other: b1 is moved to b2 + 3 x and b2 to b1 + 3 x, so their straight paths
  // cross. ITK's convention (output point -> moving point) makes the pushed positions the fixed landmarks and the
  // original boundary points the moving ones: T(b2 + 3 x) = b1, so the output shows b1's tissue at b2 + 3 x.
  const PointType b1 = LateralBoundaryPoint(labels, 40.0);
  const PointType b2 = LateralBoundaryPoint(labels, 48.0);
  VectorType outward;
  outward.Fill(0.0);
  outward[0] = 3.0;
  std::cout << "b1 " << b1 << " b2 " << b2 << "\n";
  Landmarks landmarks;
  landmarks.Fixed = { b2 + outward, b1 + outward };
  landmarks.Moving = { b1, b2 };
  // Pins: the corners of the cropped grid's voxel centres.
  const auto size = labels->GetLargestPossibleRegion().GetSize();
  for (int corner = 0; corner < 8; ++corner)
  {
    LabelImageType::IndexType index;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      index[d] = (corner >> d) & 1 ? itk::IndexValueType(size[d]) - 1 : 0;
    }
    PointType x;
    labels->TransformIndexToPhysicalPoint(index, x);
    landmarks.Fixed.push_back(x);
    landmarks.Moving.push_back(x);
  }

  // (a) ITK's thin-plate spline: source = fixed (output) landmarks, target = moving ones, resampled output = input(T).
  auto tps = TPSType::New();
  auto source = TPSType::PointSetType::New();
  auto target = TPSType::PointSetType::New();
  for (std::size_t k = 0; k < landmarks.Fixed.size(); ++k)
  {
    source->SetPoint(k, landmarks.Fixed[k]);
    target->SetPoint(k, landmarks.Moving[k]);
  }
  tps->SetSourceLandmarks(source);
  tps->SetTargetLandmarks(target);
  tps->ComputeWMatrix();
  auto resample = itk::ResampleImageFilter<LabelImageType, LabelImageType>::New();
  resample->SetInput(labels);
  resample->SetTransform(tps);
  resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<LabelImageType, double>::New());
  resample->UseReferenceImageOn();
  resample->SetReferenceImage(labels);
  resample->SetDefaultPixelValue(0);
  resample->Update();
  const foldfree::SurfaceCheckReport thinPlate = CheckLabelSurface(resample->GetOutput(), "ITK thin-plate spline");
  auto toField = itk::TransformToDisplacementFieldFilter<FieldType, double>::New();
  toField->SetTransform(tps);
  toField->SetReferenceImage(labels);
  toField->UseReferenceImageOn();
  toField->Update();
  auto tpsAnalysis = AnalysisType::New();
  tpsAnalysis->SetDisplacementField(toField->GetOutput());
  tpsAnalysis->Update();
  std::cout << "ITK thin-plate spline: " << tpsAnalysis->GetCentralDifferenceFoldedVoxels()
            << " folded voxels, min det J " << tpsAnalysis->GetMinimumJacobianDeterminant() << "\n";

  // (b) The foldover-free map on the same landmarks and grid.
  const FoldFreeLabelWarp warp = WarpLabelsFoldoverFree(labels, landmarks);
  const FilterType::Pointer & filter = warp.Filter;
  const foldfree::SurfaceCheckReport & foldFree = warp.Surface;
  // The same maps applied to the vertices of the unwarped surface: a folding map makes it self-intersect.
  const foldfree::TriangleSurface surface =
    foldfree::ExtractLabelSurface(foldfree::ScalarVolumeFromImage(labels.GetPointer()), PrecentralL);
  const foldfree::SurfaceCheckReport tpsVertices = foldfree::CheckSurface(WarpVertices(surface, *tps));
  const foldfree::SurfaceCheckReport ffVertices =
    foldfree::CheckSurface(WarpVertices(surface, *filter->GetTransform()));
  std::cout << "vertices through TPS: " << tpsVertices.SelfIntersectingPairs
            << " self-intersecting pairs; through FoldFree: " << ffVertices.SelfIntersectingPairs << "\n";
  std::cout << "seconds " << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << "\n";

  RecordProperty("tps_label_components", thinPlate.Components);
  RecordProperty("tps_label_euler", static_cast<int>(thinPlate.EulerCharacteristic));
  RecordProperty("foldfree_label_components", foldFree.Components);
  RecordProperty("foldfree_label_euler", static_cast<int>(foldFree.EulerCharacteristic));

  ASSERT_TRUE(original.Closed);
  EXPECT_EQ(original.SelfIntersectingPairs, 0);

  // ITK's thin-plate spline folds the grid there, the nearest-neighbour warp reads the atlas twice across the
  // fold and the label surface changes topology (measured: 2 components, chi 4 -> 5 components, chi 10), and the
  // unwarped surface's vertices, moved by the same map, self-intersect (433 pairs).
  EXPECT_GT(tpsAnalysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_LT(tpsAnalysis->GetMinimumJacobianDeterminant(), 0.0);
  EXPECT_TRUE(thinPlate.Components != original.Components ||
              thinPlate.EulerCharacteristic != original.EulerCharacteristic || thinPlate.NonManifoldEdges > 0 ||
              thinPlate.SelfIntersectingPairs > 0);
  EXPECT_GT(tpsVertices.SelfIntersectingPairs, 0);

  // The foldover-free map reaches the landmarks with det J > 0 at every output voxel, and moves the surface without
  // any self-intersection. Its nearest-neighbour label map is a closed manifold surface too, but it is NOT asserted
  // to keep the components and chi: the rerouted crossing rotates the tissue between the pair, det J drops to
  // 0.15, the boundary is sheared into filaments thinner than a voxel and nearest-neighbour sampling breaks them
  // into single-voxel islands (measured: 5 components, chi 10, as for the thin-plate spline). A diffeomorphism keeps
  // the topology of the continuous region, not of its voxelisation.
  ASSERT_NO_FATAL_FAILURE(ExpectFoldoverFree(warp, landmarks, ffVertices));
  EXPECT_EQ(foldFree.NonManifoldEdges, 0);
  EXPECT_EQ(foldFree.SelfIntersectingPairs, 0);
}

// The thesis's own comparison (Sec. 4.4.1, Fig. 4-5): one boundary point pushed outward by a free-form deformation
// with a single large B-spline coefficient, the classic way to fold a grid, against the foldover-free map on the same
// single landmark. The FFD folds and its nearest-neighbour label map gains a handle; the foldover-free map's label map
// keeps the components and the Euler characteristic of the unwarped surface.
TEST(PrecentralFold, BSplineFreeFormDeformationFoldsTheSurfaceFoldoverFreeMapDoesNot)
{
  if (foldfree::testing::PackageFile("mricron-data", "aal.nii.gz").empty())
  {
    GTEST_SKIP() << "Debian package mricron-data (aal.nii.gz) is not installed";
  }
  const auto start = std::chrono::steady_clock::now();
  const LabelImageType::Pointer labels = ReadCroppedPrecentral(15.0);
  const foldfree::SurfaceCheckReport original = CheckLabelSurface(labels, "unwarped");

  // The lateral boundary point at z = 40 (b1 of the test above) pushed 12 mm outward (+x, left), control points 10 mm
  // apart. Scanned (z 30-60, spacing 6-10 mm, push 6-13 mm): at spacing 10 mm the FFD folds from a 10 mm push on, but
  // its label map changes topology only from 12 mm (z 38, 40 and 42 alike: chi 4 -> 2; 13 mm: a third component).
  const double gridSpacing = 10.0;
  const PointType b = LateralBoundaryPoint(labels, 40.0);
  VectorType push;
  push.Fill(0.0);
  push[0] = 12.0;
  const PointType pushed = b + push;
  std::cout << "b " << b << " pushed to " << pushed << ", control-point spacing " << gridSpacing << " mm\n";

  // (a) The one-shot B-spline FFD, resampled with nearest neighbour.
  const BSplineType::Pointer ffd = SingleControlPointFFD(labels, gridSpacing, pushed, push);
  auto resample = itk::ResampleImageFilter<LabelImageType, LabelImageType>::New();
  resample->SetInput(labels);
  resample->SetTransform(ffd);
  resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<LabelImageType, double>::New());
  resample->UseReferenceImageOn();
  resample->SetReferenceImage(labels);
  resample->SetDefaultPixelValue(0);
  resample->Update();
  const foldfree::SurfaceCheckReport freeForm = CheckLabelSurface(resample->GetOutput(), "B-spline FFD");
  auto toField = itk::TransformToDisplacementFieldFilter<FieldType, double>::New();
  toField->SetTransform(ffd);
  toField->SetReferenceImage(labels);
  toField->UseReferenceImageOn();
  toField->Update();
  auto ffdAnalysis = AnalysisType::New();
  ffdAnalysis->SetDisplacementField(toField->GetOutput());
  ffdAnalysis->Update();
  std::cout << "B-spline FFD: " << ffdAnalysis->GetCentralDifferenceFoldedVoxels() << " folded voxels, min det J "
            << ffdAnalysis->GetMinimumJacobianDeterminant() << "\n";

  // (b) The foldover-free map: fixed landmark b + p, moving landmark b (b's tissue appears at b + p), the crop's
  // corners pinned.
  Landmarks landmarks;
  landmarks.Fixed = { pushed };
  landmarks.Moving = { b };
  const auto size = labels->GetLargestPossibleRegion().GetSize();
  for (int corner = 0; corner < 8; ++corner)
  {
    LabelImageType::IndexType index;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      index[d] = (corner >> d) & 1 ? itk::IndexValueType(size[d]) - 1 : 0;
    }
    PointType x;
    labels->TransformIndexToPhysicalPoint(index, x);
    landmarks.Fixed.push_back(x);
    landmarks.Moving.push_back(x);
  }
  const FoldFreeLabelWarp warp = WarpLabelsFoldoverFree(labels, landmarks);
  const FilterType::Pointer & filter = warp.Filter;
  const foldfree::SurfaceCheckReport & foldFree = warp.Surface;
  const foldfree::TriangleSurface surface =
    foldfree::ExtractLabelSurface(foldfree::ScalarVolumeFromImage(labels.GetPointer()), PrecentralL);
  const foldfree::SurfaceCheckReport ffdVertices = foldfree::CheckSurface(WarpVertices(surface, *ffd));
  const foldfree::SurfaceCheckReport ffVertices =
    foldfree::CheckSurface(WarpVertices(surface, *filter->GetTransform()));
  std::cout << "vertices through the FFD: " << ffdVertices.SelfIntersectingPairs
            << " self-intersecting pairs; through FoldFree: " << ffVertices.SelfIntersectingPairs << "\n";

  // (c) Before/after pictures seen from the front, so that the lateral push shows in the outline; the warped ones
  // coloured by det J (white 1, blue compressed, red stretched, magenta folded).
  std::string reason;
  if (foldfree::CanRenderOffscreen(reason))
  {
    const auto directory = foldfree::testing::TestOutputDirectory("PrecentralFold");
    foldfree::SurfaceRenderingOptions options;
    options.Camera = foldfree::CameraPreset::Anterior;
    options.ScalarMinimum = 0.0;
    options.ScalarMaximum = 2.0;
    foldfree::RenderedSurface unwarped;
    unwarped.Surface = surface;
    foldfree::RenderSurfacesToPNG({ unwarped }, options, (directory / "precentral-original.png").string());
    const foldfree::RenderedSurface freeFormPicture = ColouredByJacobian(
      foldfree::ExtractLabelSurface(foldfree::ScalarVolumeFromImage(resample->GetOutput()), PrecentralL),
      ffdAnalysis->GetJacobianDeterminantImage());
    const foldfree::RenderedSurface foldFreePicture = ColouredByJacobian(
      foldfree::ExtractLabelSurface(foldfree::ScalarVolumeFromImage(filter->GetOutput()), PrecentralL),
      filter->GetJacobianDeterminantImage());
    foldfree::RenderSurfacesToPNG({ freeFormPicture }, options, (directory / "precentral-ffd.png").string());
    foldfree::RenderSurfacesToPNG({ foldFreePicture }, options, (directory / "precentral-foldfree.png").string());
    std::cout << "det J at the surface vertices: FFD " << freeFormPicture.Scalars.minCoeff() << " to "
              << freeFormPicture.Scalars.maxCoeff() << ", FoldFree " << foldFreePicture.Scalars.minCoeff() << " to "
              << foldFreePicture.Scalars.maxCoeff() << "\n";
    std::cout << "pictures in " << directory.string() << "\n";
  }
  else
  {
    std::cout << "pictures skipped: " << reason << "\n";
  }
  std::cout << "seconds " << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << "\n";

  RecordProperty("ffd_label_components", freeForm.Components);
  RecordProperty("ffd_label_euler", static_cast<int>(freeForm.EulerCharacteristic));
  RecordProperty("foldfree_label_components", foldFree.Components);
  RecordProperty("foldfree_label_euler", static_cast<int>(foldFree.EulerCharacteristic));

  ASSERT_TRUE(original.Closed);
  EXPECT_EQ(original.SelfIntersectingPairs, 0);
  EXPECT_LT(ffd->TransformPoint(pushed).EuclideanDistanceTo(b), 1e-6);

  // The FFD folds the grid around the pushed point and the nearest-neighbour label map changes topology
  // (measured: 2 components, chi 4 -> 2 components, chi 2: the fold re-reads the atlas and closes a handle).
  EXPECT_GT(ffdAnalysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_LT(ffdAnalysis->GetMinimumJacobianDeterminant(), 0.0);
  EXPECT_TRUE(freeForm.Components != original.Components ||
              freeForm.EulerCharacteristic != original.EulerCharacteristic || freeForm.NonManifoldEdges > 0);
  // The unwarped surface's vertices moved by the FFD self-intersect (measured: 142 pairs).
  EXPECT_GT(ffdVertices.SelfIntersectingPairs, 0);

  // The foldover-free map reaches the landmark with det J > 0 everywhere, and its label map keeps the topology.
  ASSERT_NO_FATAL_FAILURE(ExpectFoldoverFree(warp, landmarks, ffVertices));
  EXPECT_EQ(foldFree.Components, original.Components);
  EXPECT_EQ(foldFree.EulerCharacteristic, original.EulerCharacteristic);
  EXPECT_EQ(foldFree.NonManifoldEdges, 0);
  EXPECT_EQ(foldFree.SelfIntersectingPairs, 0);
}
