// The ITK part of ShapeDeformation on synthetic images: an image deformed through the identity is itself, a binary
// shape's outline is triangulated inside the mask, and the magnifier enlarges its ROI by the zoom without a fold.
#include "ffFoldoverFreeMagnifier.h"

#include "ffInputErrorMessage.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

// A width x height image of a smooth ramp plus a bump.
PlanarImage::Pointer
Ramp(int width, int height)
{
  auto image = PlanarImage::New();
  PlanarImage::SizeType size;
  size[0] = itk::SizeValueType(width);
  size[1] = itk::SizeValueType(height);
  image->SetRegions(size);
  image->Allocate();
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      image->GetBufferPointer()[y * width + x] =
        float(x + 2.0 * y + 40.0 * std::exp(-((x - 32.0) * (x - 32.0) + (y - 30.0) * (y - 30.0)) / 50.0));
    }
  }
  return image;
}

TEST(PlanarImageWarp, TheIdentityReproducesTheImage)
{
  const PlanarImage::Pointer image = Ramp(40, 30);
  ShapeDeformationResult identity;
  const PlanarMesh mesh = TriangulatePlanarImage(image, false, 8.0, "image");
  identity.RestVertices = mesh.Vertices;
  identity.Positions = mesh.Vertices;
  identity.Triangles = mesh.Triangles;
  const PlanarImage::Pointer warped = WarpPlanarImage(image, identity, PlanarInterpolation::Linear, -1.0);
  ASSERT_EQ(warped->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  for (std::size_t p = 0; p < 40 * 30; ++p)
  {
    ASSERT_NEAR(warped->GetBufferPointer()[p], image->GetBufferPointer()[p], 1e-3) << "pixel " << p;
  }
}

TEST(PlanarImageWarp, AShapeIsTriangulatedInsideItsMask)
{
  auto mask = PlanarImage::New();
  PlanarImage::SizeType size;
  size[0] = 50;
  size[1] = 40;
  mask->SetRegions(size);
  mask->Allocate();
  mask->FillBuffer(0.0f);
  for (int y = 10; y <= 30; ++y)
  {
    for (int x = 5; x <= 40; ++x)
    {
      mask->GetBufferPointer()[y * 50 + x] = 1.0f;
    }
  }
  const PlanarMesh mesh = TriangulatePlanarImage(mask, true, 4.0, "--shape 'm.png'");
  ASSERT_GT(mesh.Triangles.rows(), 10);
  EXPECT_GE(mesh.Vertices.col(0).minCoeff(), 4.0 - 1e-9);
  EXPECT_LE(mesh.Vertices.col(0).maxCoeff(), 41.0 + 1e-9);
  EXPECT_GE(mesh.Vertices.col(1).minCoeff(), 9.0 - 1e-9);
  EXPECT_LE(mesh.Vertices.col(1).maxCoeff(), 31.0 + 1e-9);
  mask->FillBuffer(0.0f);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { TriangulatePlanarImage(mask, true, 4.0, "--shape 'm.png'"); }),
                       "--shape 'm.png': the mask has no shape"));
}

TEST(FoldoverFreeMagnifier, TheROIIsEnlargedByTheZoomWithoutAFold)
{
  MagnifierSettings settings;
  settings.ROI = { 26, 24, 12, 12 };
  settings.Zoom = 1.5;
  settings.Step = 4.0;
  const MagnifierPlan plan = PlanMagnification(64, 60, settings);
  ASSERT_TRUE(plan.Deformation.Converged) << plan.Deformation.StopReason;
  EXPECT_NEAR(plan.MeasuredZoom.x(), 1.5, 1e-3);
  EXPECT_NEAR(plan.MeasuredZoom.y(), 1.5, 1e-3);
  EXPECT_EQ(plan.Deformation.Distortion.FlippedTriangles, 0);
  // The patch covers the enlarged ROI [23, 41] x [21, 39].
  EXPECT_EQ(plan.PatchColumn, 23);
  EXPECT_EQ(plan.PatchRow, 21);
  EXPECT_EQ(plan.PatchWidth, 19);
  EXPECT_EQ(plan.PatchHeight, 19);

  const PlanarImage::Pointer image = Ramp(64, 60);
  const MagnifiedFrame frame = MagnifyFrame(image, plan);
  ASSERT_EQ(frame.Image->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  // The image border holds; the enlarged ROI's centre shows the ROI's centre.
  EXPECT_NEAR(frame.Image->GetBufferPointer()[0], image->GetBufferPointer()[0], 1e-3);
  EXPECT_NEAR(frame.Image->GetBufferPointer()[30 * 64 + 32], image->GetBufferPointer()[30 * 64 + 32], 2.0);
  EXPECT_LE(frame.BlendedSeam, frame.NaiveSeam + 1e-9);

  const nlohmann::json json = plan.ToJSON();
  EXPECT_EQ(json["solve"]["unit"], "pixel");
  EXPECT_EQ(json["quality"]["folded"], 0);
  EXPECT_EQ(json["constraints"]["count"], plan.Constraints.size());
  EXPECT_LE(json["constraints"]["max_residual"].get<double>(), 1e-3);
  EXPECT_EQ(json["interpolation"], "bspline");
  EXPECT_EQ(frame.ToJSON()["seam_jump"].get<double>(), frame.BlendedSeam);
}

TEST(FoldoverFreeMagnifier, BadSettingsNameTheOption)
{
  MagnifierSettings settings;
  settings.ROI = { 26, 24, 12, 12 };
  settings.Zoom = 1.0;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PlanMagnification(64, 60, settings); }), "--zoom"));
  settings.Zoom = 1.5;
  settings.ROI = { 60, 24, 12, 12 };
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PlanMagnification(64, 60, settings); }), "--roi"));
  settings.ROI = { 26, 24, 12, 12 };
  settings.Zoom = 4.0;
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { PlanMagnification(64, 60, settings); }), "must stay two --step cells inside"));
}

} // namespace
