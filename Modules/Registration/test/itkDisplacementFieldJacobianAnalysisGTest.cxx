#include "itkDisplacementFieldJacobianAnalysis.h"

#include <gtest/gtest.h>

#include "itkAffineTransform.h"
#include "itkCommand.h"
#include "itkDisplacementFieldJacobianDeterminantFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTransformToDisplacementFieldFilter.h"
#include "itkVersor.h"

#include <vnl/vnl_det.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <sstream>

namespace
{
template <unsigned int VDimension>
using MatrixType = itk::Matrix<double, VDimension, VDimension>;
template <unsigned int VDimension>
using PointType = itk::Point<double, VDimension>;
template <unsigned int VDimension>
using RealVector = itk::Vector<double, VDimension>;
template <typename T, unsigned int VDimension>
using FieldType = itk::Image<itk::Vector<T, VDimension>, VDimension>;

template <unsigned int VDimension>
struct Geometry
{
  itk::Size<VDimension> Size;
  itk::Vector<double, VDimension> Spacing;
  PointType<VDimension> Origin;
  MatrixType<VDimension> Direction;
};

template <unsigned int VDimension>
double
Det(const MatrixType<VDimension> & m)
{
  return vnl_det(m.GetVnlMatrix());
}

/** Colin27's direction diag(-1,-1,1) in 3D; in 2D diag(-1, 1), a direction whose determinant is -1. */
template <unsigned int VDimension>
MatrixType<VDimension>
FlippedDirection()
{
  MatrixType<VDimension> d;
  d.SetIdentity();
  d(0, 0) = -1.0;
  if (VDimension == 3)
  {
    d(1, 1) = -1.0;
  }
  return d;
}

/** A fixed "random" rotation (no axis aligned with the grid). */
template <unsigned int VDimension>
MatrixType<VDimension>
RotatedDirection()
{
  MatrixType<VDimension> d;
  if constexpr (VDimension == 3)
  {
    itk::Versor<double> versor;
    itk::Versor<double>::VectorType axis;
    axis[0] = 0.31;
    axis[1] = -0.72;
    axis[2] = 0.54;
    axis.Normalize();
    versor.Set(axis, 0.83);
    d = versor.GetMatrix();
  }
  else
  {
    const double angle = 0.83;
    d(0, 0) = std::cos(angle);
    d(0, 1) = -std::sin(angle);
    d(1, 0) = std::sin(angle);
    d(1, 1) = std::cos(angle);
  }
  return d;
}

template <unsigned int VDimension>
Geometry<VDimension>
MakeGeometry(const std::array<unsigned int, 3> & size, const MatrixType<VDimension> & direction)
{
  const double spacing[3] = { 0.8, 1.1, 1.3 };
  const double origin[3] = { 37.5, -21.0, 12.25 };
  Geometry<VDimension> g;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    g.Size[d] = size[d];
    g.Spacing[d] = spacing[d];
    g.Origin[d] = origin[d];
  }
  g.Direction = direction;
  return g;
}

/** A field on `g` whose vector at voxel `index` (physical point `x`) is u(x, index). */
template <typename T, unsigned int VDimension>
typename FieldType<T, VDimension>::Pointer
MakeField(
  const Geometry<VDimension> & g,
  const std::function<RealVector<VDimension>(const PointType<VDimension> &, const itk::Index<VDimension> &)> & u)
{
  using Field = FieldType<T, VDimension>;
  auto field = Field::New();
  field->SetRegions(typename Field::RegionType(g.Size));
  field->SetSpacing(g.Spacing);
  field->SetOrigin(g.Origin);
  field->SetDirection(g.Direction);
  field->Allocate();
  for (itk::ImageRegionIteratorWithIndex<Field> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    PointType<VDimension> x;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    const RealVector<VDimension> value = u(x, it.GetIndex());
    typename Field::PixelType pixel;
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      pixel[c] = static_cast<T>(value[c]);
    }
    it.Set(pixel);
  }
  return field;
}

template <typename T, unsigned int VDimension>
using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType<T, VDimension>>;

template <typename T, unsigned int VDimension>
typename AnalysisType<T, VDimension>::Pointer
Analyse(const FieldType<T, VDimension> * field)
{
  auto analysis = AnalysisType<T, VDimension>::New();
  analysis->SetDisplacementField(field);
  analysis->GenerateDigitalDiffeomorphismImageOn();
  analysis->Update();
  return analysis;
}

/** Float fields hold u to ~1e-7 relative; differences over ~1 mm spacing lose about that much in det J. */
template <typename T>
double
Tolerance()
{
  return std::is_same<T, float>::value ? 2e-4 : 1e-9;
}

/** Number of voxels of a geometry. */
template <unsigned int VDimension>
itk::SizeValueType
VoxelCount(const Geometry<VDimension> & g)
{
  itk::SizeValueType n = 1;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    n *= g.Size[d];
  }
  return n;
}

template <unsigned int VDimension>
MatrixType<VDimension>
AffineMatrix(bool reflect)
{
  // Arbitrary, with off-diagonal terms in every row; det 1.0857 (3D) or 1.0325 (2D).
  const double values[3][3] = { { 1.1, 0.15, -0.05 }, { 0.08, 0.95, 0.12 }, { -0.1, 0.07, 1.05 } };
  MatrixType<VDimension> a;
  for (unsigned int r = 0; r < VDimension; ++r)
  {
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      a(r, c) = values[r][c];
    }
  }
  if (reflect)
  {
    // A reflection of physical x: det A < 0, so the map folds everywhere.
    for (unsigned int r = 0; r < VDimension; ++r)
    {
      a(r, 0) = -a(r, 0);
    }
  }
  return a;
}

/** u(x) = (A - I) x + b: phi(x) = A x + b, whose Jacobian is A everywhere, for every finite difference. */
template <typename T, unsigned int VDimension>
void
ExpectAffineFieldHasDetAEverywhere(const MatrixType<VDimension> & direction, bool reflect)
{
  const auto g = MakeGeometry<VDimension>({ 14, 12, 10 }, direction);
  const auto a = AffineMatrix<VDimension>(reflect);
  RealVector<VDimension> b;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    b[d] = 2.0 - 1.5 * d;
  }
  const auto field = MakeField<T, VDimension>(g,
                                              [&](const PointType<VDimension> & x, const itk::Index<VDimension> &)
                                              {
                                                RealVector<VDimension> u =
                                                  a * x.GetVectorFromOrigin() - x.GetVectorFromOrigin() + b;
                                                return u;
                                              });
  const auto analysis = Analyse<T, VDimension>(field);
  const double detA = Det<VDimension>(a);
  const double tolerance = Tolerance<T>();

  using Image = typename AnalysisType<T, VDimension>::OutputImageType;
  itk::ImageRegionConstIteratorWithIndex<Image> cd(analysis->GetJacobianDeterminantImage(),
                                                   analysis->GetJacobianDeterminantImage()->GetLargestPossibleRegion());
  itk::ImageRegionConstIteratorWithIndex<Image> dd(
    analysis->GetDigitalDiffeomorphismImage(), analysis->GetDigitalDiffeomorphismImage()->GetLargestPossibleRegion());
  double worst = 0.0;
  for (; !cd.IsAtEnd(); ++cd, ++dd)
  {
    worst = std::max({ worst, std::abs(cd.Get() - detA), std::abs(dd.Get() - detA) });
  }
  EXPECT_LT(worst, tolerance) << "det A " << detA;
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), detA, tolerance);
  EXPECT_NEAR(analysis->GetMaximumJacobianDeterminant(), detA, tolerance);
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), detA, tolerance);
  EXPECT_EQ(analysis->GetNumberOfVoxelsInStatistics(), VoxelCount(g));
  if (reflect)
  {
    EXPECT_LT(detA, 0.0);
    EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), VoxelCount(g));
    EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), VoxelCount(g));
    // Every cell of the grid is inverted as a whole: NDV = (cells) * (cell volume) * |det A|.
    double cells = 1.0;
    double cellVolume = 1.0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      cells *= static_cast<double>(g.Size[d] - 1);
      cellVolume *= g.Spacing[d];
    }
    EXPECT_NEAR(analysis->GetNonDiffeomorphicVolume(),
                cells * cellVolume * std::abs(detA),
                1e-6 * cells * cellVolume + tolerance * cells * cellVolume);
  }
  else
  {
    EXPECT_GT(detA, 0.0);
    EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
    EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 0u);
    EXPECT_EQ(analysis->GetNonDiffeomorphicVolume(), 0.0);
    EXPECT_NEAR(analysis->GetMeanLogJacobian(), std::log(detA), tolerance);
    // Constant det J: zero spread (float rounding spreads det J by ~1e-6 at most).
    EXPECT_LT(analysis->GetSDLogJacobian(), tolerance);
  }
}

template <typename T, unsigned int VDimension>
void
ExpectAffineCases()
{
  for (const auto & direction : { FlippedDirection<VDimension>(), RotatedDirection<VDimension>() })
  {
    for (bool reflect : { false, true })
    {
      SCOPED_TRACE(std::string("direction ") + (direction == FlippedDirection<VDimension>() ? "flipped" : "rotated") +
                   (reflect ? ", reflecting A" : ", orientation-preserving A"));
      ExpectAffineFieldHasDetAEverywhere<T, VDimension>(direction, reflect);
    }
  }
}

TEST(DisplacementFieldJacobianAnalysis, AffineFieldHasDetAEverywhere3D)
{
  ExpectAffineCases<double, 3>();
  ExpectAffineCases<float, 3>();
}

TEST(DisplacementFieldJacobianAnalysis, AffineFieldHasDetAEverywhere2D)
{
  ExpectAffineCases<double, 2>();
  ExpectAffineCases<float, 2>();
}

// The field comes from ITK's own TransformToDisplacementFieldFilter, so the test does not depend on how this file
// builds fields; ITK writes u(x) = T(x) - x on the reference grid.
TEST(DisplacementFieldJacobianAnalysis, FieldFromTransformToDisplacementFieldFilter)
{
  using Field = FieldType<double, 3>;
  const auto g = MakeGeometry<3>({ 16, 14, 12 }, RotatedDirection<3>());
  auto reference = Field::New();
  reference->SetRegions(Field::RegionType(g.Size));
  reference->SetSpacing(g.Spacing);
  reference->SetOrigin(g.Origin);
  reference->SetDirection(g.Direction);

  auto transform = itk::AffineTransform<double, 3>::New();
  transform->SetMatrix(AffineMatrix<3>(false));
  itk::AffineTransform<double, 3>::OutputVectorType translation;
  translation[0] = 4.0;
  translation[1] = -2.5;
  translation[2] = 7.0;
  transform->SetTranslation(translation);

  auto toField = itk::TransformToDisplacementFieldFilter<Field, double>::New();
  toField->SetTransform(transform);
  toField->SetReferenceImage(reference);
  toField->UseReferenceImageOn();
  toField->Update();

  const auto analysis = Analyse<double, 3>(toField->GetOutput());
  const double detA = Det<3>(AffineMatrix<3>(false));
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), detA, 1e-9);
  EXPECT_NEAR(analysis->GetMaximumJacobianDeterminant(), detA, 1e-9);
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), detA, 1e-9);
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 0u);
}

// Documents the ITK 5.2 bug DESIGN.md mentions: DisplacementFieldJacobianDeterminantFilter differentiates along
// index axes and divides by the spacing, but never applies the direction. For u = (A - I) x + b on a grid with
// direction D it therefore returns det(I + (A - I) D) instead of det A.
TEST(DisplacementFieldJacobianAnalysis, ItkFilterIgnoresDirectionButThisClassDoesNot)
{
  // Stretch of physical x and a shear coupling x and z; Colin27's direction flips x and y.
  MatrixType<3> a;
  a.SetIdentity();
  a(0, 0) = 1.2;
  a(0, 2) = 0.3;
  a(2, 0) = 0.2;
  const MatrixType<3> d = FlippedDirection<3>();
  MatrixType<3> identity;
  identity.SetIdentity();
  const double detA = Det<3>(a);                                 // 1.2 - 0.06 = 1.14
  const double itkValue = Det<3>(identity + (a - identity) * d); // 0.8 + 0.06 = 0.86
  ASSERT_GT(std::abs(itkValue - detA), 1e-3);

  const auto g = MakeGeometry<3>({ 12, 11, 10 }, d);
  const auto field = MakeField<double, 3>(g,
                                          [&](const PointType<3> & x, const itk::Index<3> &) {
                                            return RealVector<3>(a * x.GetVectorFromOrigin() - x.GetVectorFromOrigin());
                                          });

  auto itkFilter = itk::DisplacementFieldJacobianDeterminantFilter<FieldType<double, 3>, double>::New();
  itkFilter->SetInput(field);
  itkFilter->SetUseImageSpacingOn();
  itkFilter->Update();
  const auto analysis = Analyse<double, 3>(field);

  // Interior voxels only: at the border ITK's zero-flux boundary halves the difference, a separate matter.
  itk::Index<3> interior{ { 5, 5, 5 } };
  EXPECT_NEAR(itkFilter->GetOutput()->GetPixel(interior), itkValue, 1e-9);
  EXPECT_GT(std::abs(itkFilter->GetOutput()->GetPixel(interior) - detA), 1e-3);
  EXPECT_NEAR(analysis->GetJacobianDeterminantImage()->GetPixel(interior), detA, 1e-9);
}

// With the identity direction ITK's filter is right, so it cross-checks the central differences at interior voxels.
TEST(DisplacementFieldJacobianAnalysis, AgreesWithItkFilterForIdentityDirection)
{
  MatrixType<3> identity;
  identity.SetIdentity();
  const auto g = MakeGeometry<3>({ 14, 13, 12 }, identity);
  const auto field = MakeField<double, 3>(g,
                                          [](const PointType<3> & x, const itk::Index<3> &)
                                          {
                                            RealVector<3> u;
                                            u[0] = 2.0 * std::sin(x[1] / 5.0) + 0.5 * std::cos(x[0] / 3.0);
                                            u[1] = 1.5 * std::cos(x[2] / 4.0) * std::sin(x[0] / 6.0);
                                            u[2] = 1.8 * std::sin(x[0] / 7.0 + x[1] / 9.0);
                                            return u;
                                          });
  auto itkFilter = itk::DisplacementFieldJacobianDeterminantFilter<FieldType<double, 3>, double>::New();
  itkFilter->SetInput(field);
  itkFilter->SetUseImageSpacingOn();
  itkFilter->Update();
  const auto analysis = Analyse<double, 3>(field);
  double worst = 0.0;
  itk::ImageRegion<3> interior = field->GetLargestPossibleRegion();
  interior.ShrinkByRadius(1);
  for (itk::ImageRegionConstIteratorWithIndex<itk::Image<double, 3>> it(itkFilter->GetOutput(), interior);
       !it.IsAtEnd();
       ++it)
  {
    worst = std::max(worst, std::abs(it.Get() - analysis->GetJacobianDeterminantImage()->GetPixel(it.GetIndex())));
  }
  EXPECT_LT(worst, 1e-12);
}

/** u = (1.0 sin(x/8) + 1.5 sin(y/7), 0.8 sin(y/6) + 1.2 cos(z/5), 1.6 sin(x/9) + 0.6 cos(z/10)) mm. */
RealVector<3>
SmoothField(const PointType<3> & p)
{
  RealVector<3> u;
  u[0] = 1.0 * std::sin(p[0] / 8.0) + 1.5 * std::sin(p[1] / 7.0);
  u[1] = 0.8 * std::sin(p[1] / 6.0) + 1.2 * std::cos(p[2] / 5.0);
  u[2] = 1.6 * std::sin(p[0] / 9.0) + 0.6 * std::cos(p[2] / 10.0);
  return u;
}

double
SmoothFieldDetJ(const PointType<3> & p)
{
  MatrixType<3> j;
  j.SetIdentity();
  j(0, 0) += 1.0 / 8.0 * std::cos(p[0] / 8.0);
  j(0, 1) += 1.5 / 7.0 * std::cos(p[1] / 7.0);
  j(1, 1) += 0.8 / 6.0 * std::cos(p[1] / 6.0);
  j(1, 2) += -1.2 / 5.0 * std::sin(p[2] / 5.0);
  j(2, 0) += 1.6 / 9.0 * std::cos(p[0] / 9.0);
  j(2, 2) += -0.6 / 10.0 * std::sin(p[2] / 10.0);
  return Det<3>(j);
}

/** Largest |CD det J - analytic det J| over the interior voxels of a grid, sampled at every `stride`-th voxel. */
double
SmoothFieldError(const Geometry<3> & g, unsigned int stride)
{
  const auto field =
    MakeField<double, 3>(g, [](const PointType<3> & x, const itk::Index<3> &) { return SmoothField(x); });
  const auto analysis = Analyse<double, 3>(field);
  double worst = 0.0;
  itk::ImageRegion<3> interior = field->GetLargestPossibleRegion();
  interior.ShrinkByRadius(stride);
  for (itk::ImageRegionConstIteratorWithIndex<itk::Image<double, 3>> it(analysis->GetJacobianDeterminantImage(),
                                                                        interior);
       !it.IsAtEnd();
       ++it)
  {
    bool onCoarseGrid = true;
    for (unsigned int d = 0; d < 3; ++d)
    {
      onCoarseGrid = onCoarseGrid && it.GetIndex()[d] % stride == 0;
    }
    if (onCoarseGrid)
    {
      PointType<3> x;
      field->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      worst = std::max(worst, std::abs(it.Get() - SmoothFieldDetJ(x)));
    }
  }
  return worst;
}

// Central differences are O(h^2): along a step h d (|d| = 1) the error of a derivative of a sin(x / L) is at most
// (a / L) h^2 / (6 L^2). The largest term, 1.2 cos(z / 5) with h = 1.3, gives 2.7e-3; summed over the entries of
// det J (cofactors ~1) the error stays below 5e-3 at spacing (0.8, 1.1, 1.3). Halving the spacing divides it by 4.
TEST(DisplacementFieldJacobianAnalysis, SmoothFieldMatchesAnalyticJacobianToSecondOrder)
{
  for (const auto & direction : { FlippedDirection<3>(), RotatedDirection<3>() })
  {
    auto fine = MakeGeometry<3>({ 41, 37, 33 }, direction);
    auto coarse = fine;
    for (unsigned int d = 0; d < 3; ++d)
    {
      coarse.Size[d] = (fine.Size[d] + 1) / 2;
      coarse.Spacing[d] = 2.0 * fine.Spacing[d];
    }
    // The same physical points: every second fine voxel is a coarse voxel; compare there, away from both borders.
    const double fineError = SmoothFieldError(fine, 2);
    const double coarseError = SmoothFieldError(coarse, 1);
    EXPECT_LT(fineError, 5e-3);
    EXPECT_GT(fineError, 0.0);
    EXPECT_NEAR(coarseError / fineError, 4.0, 0.5) << "coarse " << coarseError << " fine " << fineError;
    const std::string name = direction == FlippedDirection<3>() ? "Flipped" : "Rotated";
    RecordProperty(name + "FineError", std::to_string(fineError));
    RecordProperty(name + "CoarseError", std::to_string(coarseError));
  }
}

/** Unit vector of index axis 0 in physical space: the direction's first column. */
template <unsigned int VDimension>
RealVector<VDimension>
FirstAxis(const MatrixType<VDimension> & direction)
{
  RealVector<VDimension> axis;
  for (unsigned int r = 0; r < VDimension; ++r)
  {
    axis[r] = direction(r, 0);
  }
  return axis;
}

// The folded slab: phi restricted to index axis 0 is the piecewise linear f(i) (voxel units): slope +1 up to
// i = a = 10, slope -2 (a reflection with stretch) from a to b = 17, slope +1 after. Inside the fold det J = -2
// exactly; at i = a and i = b the central difference averages one step of each kind: det J = (1 - 2) / 2 = -0.5.
// So the folded voxels are exactly the slabs i in [a, b], for central differences and for the stencils (forward
// stencils fold on [a, b-1], backward ones on [a+1, b]); no determinant is near 0, so no count hinges on rounding.
constexpr itk::IndexValueType SlabFirst = 10;
constexpr itk::IndexValueType SlabLast = 17;

double
SlabProfile(itk::IndexValueType i)
{
  if (i <= SlabFirst)
  {
    return static_cast<double>(i);
  }
  if (i <= SlabLast)
  {
    return static_cast<double>(SlabFirst - 2 * (i - SlabFirst));
  }
  return static_cast<double>(SlabFirst - 2 * (SlabLast - SlabFirst) + (i - SlabLast));
}

template <typename T, unsigned int VDimension>
void
ExpectFoldedSlabCountedExactly(const MatrixType<VDimension> & direction)
{
  const auto g = MakeGeometry<VDimension>({ 30, 12, 10 }, direction);
  const itk::IndexValueType a = SlabFirst;
  const itk::IndexValueType b = SlabLast;
  const double h = g.Spacing[0];
  const RealVector<VDimension> axis = FirstAxis<VDimension>(direction);
  const auto field =
    MakeField<T, VDimension>(g,
                             [&](const PointType<VDimension> &, const itk::Index<VDimension> & index)
                             {
                               const itk::IndexValueType i = index[0];
                               return RealVector<VDimension>(axis * ((SlabProfile(i) - static_cast<double>(i)) * h));
                             });
  const auto analysis = Analyse<T, VDimension>(field);

  const itk::SizeValueType slabVoxels = VoxelCount(g) / g.Size[0];
  const itk::SizeValueType folded = static_cast<itk::SizeValueType>(b - a + 1) * slabVoxels;
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), folded);
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), folded);
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), -2.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetMaximumJacobianDeterminant(), 1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), -2.0, Tolerance<T>());

  // phi is affine on every cell; the (b - a) cell layers inside the fold are inverted with |det J| = 2, so every
  // tetrahedron of both decompositions of those cells is inverted: NDV = 2 * (their cells' volume).
  double cells = static_cast<double>(b - a);
  double cellVolume = 1.0;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    cells *= d == 0 ? 1.0 : static_cast<double>(g.Size[d] - 1);
    cellVolume *= g.Spacing[d];
  }
  EXPECT_NEAR(analysis->GetNonDiffeomorphicVolume(), 2.0 * cells * cellVolume, Tolerance<T>() * cells);

  // Learn2Reg's SDlogJ: log det J is 0 outside the fold and log(1e-9) (clamped) on the fraction p inside it; the
  // population SD of that two-valued distribution is |log 1e-9| sqrt(p (1 - p)).
  const double p = static_cast<double>(b - a + 1) / static_cast<double>(g.Size[0]);
  EXPECT_NEAR(analysis->GetSDLogJacobian(), 9.0 * std::log(10.0) * std::sqrt(p * (1.0 - p)), 1e-5);
  EXPECT_NEAR(analysis->GetMeanLogJacobian(), -9.0 * std::log(10.0) * p, 1e-5);
}

TEST(DisplacementFieldJacobianAnalysis, FoldedSlabIsCountedExactly)
{
  ExpectFoldedSlabCountedExactly<double, 3>(FlippedDirection<3>());
  ExpectFoldedSlabCountedExactly<double, 3>(RotatedDirection<3>());
  ExpectFoldedSlabCountedExactly<float, 3>(RotatedDirection<3>());
  ExpectFoldedSlabCountedExactly<double, 2>(FlippedDirection<2>());
  ExpectFoldedSlabCountedExactly<float, 2>(RotatedDirection<2>());
}

// Liu et al.'s "checkerboard problem": one voxel v0 displaced by 1.5 voxels along index axis 0, nothing else.
// Central differences at v0 never read u(v0): det J(v0) = 1; at v0 -+ e_0 they see half the jump: 1 +- 0.75.
// The forward stencils at v0 and the backward ones at v0 + e_0 see the whole jump: 1 - 1.5 = -0.5 < 0.
// In 3D 8 tetrahedra (4 per voxel, one per choice of the other axes' sides) are inverted to -0.5 of their volume
// V/6; in 2D 4 triangles to -0.5 of A/2. NDV = half the inverted volume = 8 * 0.5 * V/6 / 2 = V/3 (2D: A/2).
template <typename T, unsigned int VDimension>
void
ExpectDisplacedVoxelCaughtOnlyByDigitalDiffeomorphism(const MatrixType<VDimension> & direction)
{
  const auto g = MakeGeometry<VDimension>({ 9, 9, 9 }, direction);
  const RealVector<VDimension> axis = FirstAxis<VDimension>(direction);
  const auto field =
    MakeField<T, VDimension>(g,
                             [&](const PointType<VDimension> &, const itk::Index<VDimension> & index)
                             {
                               bool centre = true;
                               for (unsigned int d = 0; d < VDimension; ++d)
                               {
                                 centre = centre && index[d] == 4;
                               }
                               return RealVector<VDimension>(axis * (centre ? 1.5 * g.Spacing[0] : 0.0));
                             });
  const auto analysis = Analyse<T, VDimension>(field);
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), 0.25, Tolerance<T>());
  EXPECT_NEAR(analysis->GetMaximumJacobianDeterminant(), 1.75, Tolerance<T>());
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 2u);
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), -0.5, Tolerance<T>());
  double cellVolume = 1.0;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    cellVolume *= g.Spacing[d];
  }
  EXPECT_NEAR(analysis->GetNonDiffeomorphicVolume(), cellVolume / (VDimension == 3 ? 3.0 : 2.0), 1e-3 * cellVolume);

  itk::Index<VDimension> v0;
  v0.Fill(4);
  EXPECT_NEAR(analysis->GetJacobianDeterminantImage()->GetPixel(v0), 1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetDigitalDiffeomorphismImage()->GetPixel(v0), -0.5, Tolerance<T>());
  ++v0[0];
  EXPECT_NEAR(analysis->GetDigitalDiffeomorphismImage()->GetPixel(v0), -0.5, Tolerance<T>());
}

TEST(DisplacementFieldJacobianAnalysis, DisplacedVoxelIsCaughtOnlyByDigitalDiffeomorphism)
{
  ExpectDisplacedVoxelCaughtOnlyByDigitalDiffeomorphism<double, 3>(FlippedDirection<3>());
  ExpectDisplacedVoxelCaughtOnlyByDigitalDiffeomorphism<float, 3>(RotatedDirection<3>());
  ExpectDisplacedVoxelCaughtOnlyByDigitalDiffeomorphism<double, 2>(RotatedDirection<2>());
  ExpectDisplacedVoxelCaughtOnlyByDigitalDiffeomorphism<float, 2>(FlippedDirection<2>());
}

// Odd-even oscillation u = a (-1)^i e_0 on the voxels 1 <= i <= n-2 (0 on the first and last), a = 0.8 voxel.
// Central differences compare i-1 with i+1, which have equal values inside: det J = 1 there and >= 0.2 at the ends.
// Forward/backward differences see the jumps of 2a = 1.6 voxels: 1 - 1.6 < 0. The expected stencil folds are
// counted below from the 1D profile alone: a voxel is folded iff its forward or backward step along axis 0 has
// 1 + step / h <= 0 (the other axes do not vary, and the central tetrahedra reduce to the same two steps).
template <typename T, unsigned int VDimension>
void
ExpectOddEvenOscillationCaughtOnlyByDigitalDiffeomorphism(const MatrixType<VDimension> & direction)
{
  const auto g = MakeGeometry<VDimension>({ 20, 7, 6 }, direction);
  const auto n = static_cast<itk::IndexValueType>(g.Size[0]);
  const double h = g.Spacing[0];
  const RealVector<VDimension> axis = FirstAxis<VDimension>(direction);
  auto profile = [&](itk::IndexValueType i)
  { return (i >= 1 && i <= n - 2) ? 0.8 * h * (i % 2 == 0 ? 1.0 : -1.0) : 0.0; };
  const auto field = MakeField<T, VDimension>(g,
                                              [&](const PointType<VDimension> &, const itk::Index<VDimension> & index)
                                              { return RealVector<VDimension>(axis * profile(index[0])); });
  const auto analysis = Analyse<T, VDimension>(field);

  itk::SizeValueType foldedColumns = 0;
  for (itk::IndexValueType i = 0; i < n; ++i)
  {
    const bool forwardFolds = i + 1 < n && 1.0 + (profile(i + 1) - profile(i)) / h <= 0.0;
    const bool backwardFolds = i >= 1 && 1.0 + (profile(i) - profile(i - 1)) / h <= 0.0;
    foldedColumns += (forwardFolds || backwardFolds) ? 1 : 0;
  }
  // Sanity check of the rule: every column except i = 0, 1, n-2, n-1, whose steps to the zero ends are only 0.8.
  ASSERT_EQ(foldedColumns, static_cast<itk::SizeValueType>(n - 4));
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), 0.2, Tolerance<T>());
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), foldedColumns * (VoxelCount(g) / g.Size[0]));
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), 1.0 - 1.6, Tolerance<T>());
}

TEST(DisplacementFieldJacobianAnalysis, OddEvenOscillationIsCaughtOnlyByDigitalDiffeomorphism)
{
  ExpectOddEvenOscillationCaughtOnlyByDigitalDiffeomorphism<double, 3>(FlippedDirection<3>());
  ExpectOddEvenOscillationCaughtOnlyByDigitalDiffeomorphism<float, 3>(RotatedDirection<3>());
  ExpectOddEvenOscillationCaughtOnlyByDigitalDiffeomorphism<double, 2>(RotatedDirection<2>());
  ExpectOddEvenOscillationCaughtOnlyByDigitalDiffeomorphism<float, 2>(FlippedDirection<2>());
}

// One voxel cube whose top face is turned by 180 degrees about the cube's vertical axis (a rigid motion of each
// z-layer, so every corner stencil keeps its in-plane edges up to a rotation and its vertical edge's height: all 8
// corner stencils are exactly +1, and so is the central difference). The turn swaps the top vertices (0,1,1) and
// (1,0,1): the central tetrahedron {000, 110, 011, 101} (J*_2 at voxel 000) comes back with two vertices swapped,
// det -1, and likewise J*_1 at voxel 111. Only the two central stencils see it: Liu et al.'s reason for 10 stencils.
template <typename T>
void
ExpectTwistedCellCaughtOnlyByCentralTetrahedra(const MatrixType<3> & direction)
{
  const auto g = MakeGeometry<3>({ 2, 2, 2 }, direction);
  // The cell's centre; index axis 2 is physical z for the directions used here.
  PointType<3> centre = g.Origin;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 2; ++c)
    {
      centre[r] += 0.5 * direction(r, c) * g.Spacing[c];
    }
  }
  const auto field = MakeField<T, 3>(g,
                                     [&](const PointType<3> & x, const itk::Index<3> & index)
                                     {
                                       RealVector<3> u(0.0);
                                       if (index[2] == 1)
                                       {
                                         // 180 degrees about the vertical line through the centre: x -> 2c - x in
                                         // the horizontal plane.
                                         u[0] = 2.0 * (centre[0] - x[0]);
                                         u[1] = 2.0 * (centre[1] - x[1]);
                                       }
                                       return u;
                                     });
  const auto analysis = Analyse<T, 3>(field);
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_NEAR(analysis->GetMinimumJacobianDeterminant(), 1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetMaximumJacobianDeterminant(), 1.0, Tolerance<T>());
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 2u);
  EXPECT_NEAR(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), -1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetDigitalDiffeomorphismImage()->GetPixel({ { 0, 0, 0 } }), -1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetDigitalDiffeomorphismImage()->GetPixel({ { 1, 1, 1 } }), -1.0, Tolerance<T>());
  EXPECT_NEAR(analysis->GetDigitalDiffeomorphismImage()->GetPixel({ { 1, 0, 0 } }), 1.0, Tolerance<T>());
  // Both central tetrahedra (volume V/3 each) inverted to -1: NDV = (V/3 + V/3) / 2.
  const double cellVolume = g.Spacing[0] * g.Spacing[1] * g.Spacing[2];
  EXPECT_NEAR(analysis->GetNonDiffeomorphicVolume(), cellVolume / 3.0, Tolerance<T>());
}

TEST(DisplacementFieldJacobianAnalysis, TwistedCellIsCaughtOnlyByCentralTetrahedra)
{
  MatrixType<3> identity;
  identity.SetIdentity();
  ExpectTwistedCellCaughtOnlyByCentralTetrahedra<double>(identity);
  ExpectTwistedCellCaughtOnlyByCentralTetrahedra<double>(FlippedDirection<3>());
  ExpectTwistedCellCaughtOnlyByCentralTetrahedra<float>(FlippedDirection<3>());
}

// det is linear in each column, so the central-difference det J (columns = averages of the forward and backward
// columns) is exactly the mean of the 2^N corner-stencil determinants (of the available ones at a border). Hence at
// every voxel min over stencils <= det J, and a voxel folded for central differences is digitally folded (Liu et
// al.'s Proposition 5). Checked on a rough random field that folds in many places.
template <typename T, unsigned int VDimension>
void
ExpectCentralDifferenceFoldsAreDigitalFolds()
{
  const auto g = MakeGeometry<VDimension>({ 18, 16, 14 }, RotatedDirection<VDimension>());
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-0.7, 0.7);
  const auto field = MakeField<T, VDimension>(g,
                                              [&](const PointType<VDimension> &, const itk::Index<VDimension> &)
                                              {
                                                RealVector<VDimension> u;
                                                for (unsigned int d = 0; d < VDimension; ++d)
                                                {
                                                  u[d] = uniform(random);
                                                }
                                                return u;
                                              });
  const auto analysis = Analyse<T, VDimension>(field);
  EXPECT_GT(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_GT(analysis->GetDigitalDiffeomorphismFoldedVoxels(), analysis->GetCentralDifferenceFoldedVoxels());
  using Image = typename AnalysisType<T, VDimension>::OutputImageType;
  itk::ImageRegionConstIteratorWithIndex<Image> cd(analysis->GetJacobianDeterminantImage(),
                                                   analysis->GetJacobianDeterminantImage()->GetLargestPossibleRegion());
  double worst = -1.0;
  for (; !cd.IsAtEnd(); ++cd)
  {
    worst = std::max(worst, analysis->GetDigitalDiffeomorphismImage()->GetPixel(cd.GetIndex()) - cd.Get());
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), analysis->GetMinimumJacobianDeterminant());
}

TEST(DisplacementFieldJacobianAnalysis, CentralDifferenceFoldsAreDigitalFolds)
{
  ExpectCentralDifferenceFoldsAreDigitalFolds<double, 3>();
  ExpectCentralDifferenceFoldsAreDigitalFolds<float, 3>();
  ExpectCentralDifferenceFoldsAreDigitalFolds<double, 2>();
}

/** The folded-slab field of FoldedSlabIsCountedExactly (3D, double). */
FieldType<double, 3>::Pointer
FoldedSlabField()
{
  const auto g = MakeGeometry<3>({ 30, 12, 10 }, FlippedDirection<3>());
  const auto axis = FirstAxis<3>(g.Direction);
  return MakeField<double, 3>(g,
                              [&](const PointType<3> &, const itk::Index<3> & index)
                              {
                                const itk::IndexValueType i = index[0];
                                return RealVector<3>(axis * ((SlabProfile(i) - static_cast<double>(i)) * g.Spacing[0]));
                              });
}

TEST(DisplacementFieldJacobianAnalysis, MaskRestrictsStatisticsNotImages)
{
  const auto field = FoldedSlabField();
  using Mask = AnalysisType<double, 3>::MaskImageType;
  auto mask = Mask::New();
  mask->CopyInformation(field);
  mask->SetRegions(field->GetLargestPossibleRegion());
  mask->Allocate();
  // Keep i in [0, 12]: the fold [10, 17] contributes i = 10, 11, 12.
  itk::SizeValueType inMask = 0;
  for (itk::ImageRegionIteratorWithIndex<Mask> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(it.GetIndex()[0] <= 12 ? 1 : 0);
    inMask += it.Get();
  }
  auto analysis = AnalysisType<double, 3>::New();
  analysis->SetDisplacementField(field);
  analysis->SetMaskImage(mask);
  analysis->Update();
  EXPECT_EQ(analysis->GetNumberOfVoxelsInStatistics(), inMask);
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 3u * 12u * 10u);
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 3u * 12u * 10u);
  // The image itself is not masked: the fold beyond i = 12 is still there.
  EXPECT_NEAR(analysis->GetJacobianDeterminantImage()->GetPixel({ { 15, 5, 5 } }), -2.0, 1e-12);

  auto smallMask = Mask::New();
  smallMask->CopyInformation(field);
  smallMask->SetRegions(itk::Size<3>{ { 5, 5, 5 } });
  smallMask->Allocate();
  smallMask->FillBuffer(1);
  analysis->SetMaskImage(smallMask);
  EXPECT_THROW(analysis->Update(), itk::ExceptionObject);

  // Same grid size, other place: ImageToImageFilter's input check rejects it.
  auto movedMask = Mask::New();
  movedMask->CopyInformation(field);
  movedMask->SetOrigin(field->GetOrigin() + itk::Vector<double, 3>(5.0));
  movedMask->SetRegions(field->GetLargestPossibleRegion());
  movedMask->Allocate();
  movedMask->FillBuffer(1);
  analysis->SetMaskImage(movedMask);
  EXPECT_THROW(analysis->Update(), itk::ExceptionObject);

  auto emptyMask = Mask::New();
  emptyMask->CopyInformation(field);
  emptyMask->SetRegions(field->GetLargestPossibleRegion());
  emptyMask->Allocate();
  emptyMask->FillBuffer(0);
  analysis->SetMaskImage(emptyMask);
  EXPECT_THROW(analysis->Update(), itk::ExceptionObject);
}

TEST(DisplacementFieldJacobianAnalysis, ResultsDoNotDependOnTheThreadSplit)
{
  const auto field = FoldedSlabField();
  auto one = AnalysisType<double, 3>::New();
  one->SetDisplacementField(field);
  one->SetNumberOfWorkUnits(1);
  one->Update();
  auto many = AnalysisType<double, 3>::New();
  many->SetDisplacementField(field);
  many->SetNumberOfWorkUnits(7);
  many->Update();
  EXPECT_EQ(one->GetCentralDifferenceFoldedVoxels(), many->GetCentralDifferenceFoldedVoxels());
  EXPECT_EQ(one->GetDigitalDiffeomorphismFoldedVoxels(), many->GetDigitalDiffeomorphismFoldedVoxels());
  EXPECT_EQ(one->GetSDLogJacobian(), many->GetSDLogJacobian());
  EXPECT_EQ(one->GetMinimumDigitalDiffeomorphismDeterminant(), many->GetMinimumDigitalDiffeomorphismDeterminant());
  EXPECT_NEAR(one->GetNonDiffeomorphicVolume(), many->GetNonDiffeomorphicVolume(), 1e-9);
}

TEST(DisplacementFieldJacobianAnalysis, LearnToRegOffsetShiftsTheClampedLog)
{
  // With Learn2Reg's +3 nothing is clamped: det J = 1 gives log 4, -0.5 log 2.5 and -2 log 1.
  auto analysis = AnalysisType<double, 3>::New();
  analysis->SetDisplacementField(FoldedSlabField());
  analysis->SetLogJacobianOffset(3.0);
  analysis->Update();
  // Of 30 columns: 22 with det 1, 2 with det -0.5 (i = 10, 17), 6 with det -2.
  const double values[3] = { std::log(4.0), std::log(2.5), std::log(1.0) };
  const double weights[3] = { 22.0 / 30.0, 2.0 / 30.0, 6.0 / 30.0 };
  double mean = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    mean += weights[k] * values[k];
  }
  double variance = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    variance += weights[k] * (values[k] - mean) * (values[k] - mean);
  }
  EXPECT_NEAR(analysis->GetMeanLogJacobian(), mean, 1e-12);
  EXPECT_NEAR(analysis->GetSDLogJacobian(), std::sqrt(variance), 1e-12);
}

TEST(DisplacementFieldJacobianAnalysis, NonFiniteFieldFails)
{
  const auto field = FoldedSlabField();
  field->SetPixel({ { 3, 4, 5 } }, itk::Vector<double, 3>(std::nan("")));
  auto analysis = AnalysisType<double, 3>::New();
  analysis->SetDisplacementField(field);
  EXPECT_THROW(analysis->Update(), itk::ExceptionObject);
}

TEST(DisplacementFieldJacobianAnalysis, ReportsProgressAndPrintsItself)
{
  auto analysis = AnalysisType<float, 3>::New();
  EXPECT_STREQ(analysis->GetNameOfClass(), "DisplacementFieldJacobianAnalysis");
  EXPECT_FALSE(analysis->GetGenerateDigitalDiffeomorphismImage());
  int events = 0;
  float last = 0.0f;
  auto observer = itk::CStyleCommand::New();
  struct Progress
  {
    int * Events;
    float * Last;
    AnalysisType<float, 3> * Filter;
  } progress{ &events, &last, analysis.GetPointer() };
  observer->SetClientData(&progress);
  observer->SetCallback(
    [](itk::Object *, const itk::EventObject &, void * data)
    {
      auto * p = static_cast<Progress *>(data);
      ++*p->Events;
      *p->Last = p->Filter->GetProgress();
    });
  analysis->AddObserver(itk::ProgressEvent(), observer);

  const auto g = MakeGeometry<3>({ 20, 20, 20 }, FlippedDirection<3>());
  const auto field =
    MakeField<float, 3>(g, [](const PointType<3> & x, const itk::Index<3> &) { return SmoothField(x); });
  analysis->SetDisplacementField(field);
  analysis->Update();
  EXPECT_GT(events, 2);
  EXPECT_FLOAT_EQ(last, 1.0f);
  // Output 1 was not asked for: it is not allocated.
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismImage()->GetBufferPointer(), nullptr);

  std::ostringstream printed;
  analysis->Print(printed);
  EXPECT_NE(printed.str().find("DigitalDiffeomorphismFoldedVoxels: 0"), std::string::npos) << printed.str();
  EXPECT_NE(printed.str().find("LogJacobianOffset: 0"), std::string::npos);
}

} // namespace
