// `foldfree partition --png` and `foldfree skinslide --png` on CGAL's hand.off bent by the bundled landmarks: the
// pictures exist and show what they claim (stretch and compression colours; fewer highlighted skinny triangles in the
// result than in Md). CTest runs this driver under xvfb-run.
#include "ffCommand.h"
#include "ffMeshProcessingCommands.h"

#include "ffCommandRun.h"
#include "ffSurfaceRendering.h"
#include "ffTestingHelpers.h"
#include "ffTexturedSurfaceRendering.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;

/** Pixels of the left half of `image`, and of the right half short of the colour bar (the last 15 % of the width),
 * for which `match(r, g, b)` holds. */
std::pair<int, int>
CountPixels(const foldfree::TextureImage & image, const std::function<bool(int, int, int)> & match)
{
  int left = 0;
  int right = 0;
  for (int y = 0; y < image.Height; ++y)
  {
    for (int x = 0; x < image.Width * 85 / 100; ++x)
    {
      const std::size_t i = 3 * (std::size_t(y) * std::size_t(image.Width) + std::size_t(x));
      if (match(image.RGB[i], image.RGB[i + 1], image.RGB[i + 2]))
      {
        ++(x < image.Width / 2 ? left : right);
      }
    }
  }
  return { left, right };
}

TEST(MeshProcessingPictures, LabelsAndSmallestAngles)
{
  std::string reason;
  if (!foldfree::CanRenderOffscreen(reason))
  {
    GTEST_SKIP() << "no offscreen rendering here (" << reason << "); CTest runs this under xvfb-run";
  }
  const std::string hand = foldfree::testing::ExtractCGALMesh("hand.off", "MeshProcessingPictures.hand");
  if (hand.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const fs::path folder = foldfree::testing::TestOutputDirectory("MeshProcessingPictures.out");
  const std::string landmarks = foldfree::testing::DataPath("Landmarks/hand-bend.csv");

  const fs::path labels = folder / "labels.png";
  CommandRun run = foldfree::testing::RunCommand(foldfree::RunPartitionCommand,
                                                 { "--before",
                                                   hand,
                                                   "--landmarks",
                                                   landmarks,
                                                   "--output",
                                                   (folder / "parts.vtp").string(),
                                                   "--png",
                                                   labels.string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const foldfree::TextureImage labelled = foldfree::ReadTextureImage(labels.string());
  EXPECT_EQ(labelled.Width, 800);
  EXPECT_EQ(labelled.Height, 600);
  // Stretch (red end of the map) and compression (blue end) on both hands.
  const auto red = CountPixels(labelled, [](int r, int g, int b) { return r > 150 && g < 60 && b < 70; });
  const auto blue = CountPixels(labelled, [](int r, int g, int b) { return b > 150 && r < 90 && g < 110; });
  EXPECT_GT(red.first, 500);
  EXPECT_GT(red.second, 500);
  EXPECT_GT(blue.first, 500);
  EXPECT_GT(blue.second, 500);

  const fs::path angles = folder / "angles.png";
  run = foldfree::testing::RunCommand(foldfree::RunSkinSlideCommand,
                                      { "--before",
                                        hand,
                                        "--landmarks",
                                        landmarks,
                                        "--output",
                                        (folder / "slid.vtp").string(),
                                        "--png",
                                        angles.string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  // Triangles under 15 degrees are drawn in the highlight colour (magenta): Md on the left has more of them than the
  // result on the right (measured on the faces: 5.8 % and 1.4 % of the deformed ones).
  const auto magenta = CountPixels(foldfree::ReadTextureImage(angles.string()),
                                   [](int r, int g, int b) { return r > 200 && g < 80 && b > 200; });
  std::cout << "highlighted pixels: Md " << magenta.first << ", result " << magenta.second << '\n';
  EXPECT_GT(magenta.first, 0);
  EXPECT_LT(magenta.second, magenta.first);

  // An unknown view is refused before any work, and nothing is written.
  const fs::path refused = folder / "refused.vtp";
  run = foldfree::testing::RunCommand(foldfree::RunSkinSlideCommand,
                                      { "--before",
                                        hand,
                                        "--landmarks",
                                        landmarks,
                                        "--output",
                                        refused.string(),
                                        "--png",
                                        (folder / "refused.png").string(),
                                        "--camera",
                                        "sideways" });
  EXPECT_NE(run.Code, 0);
  EXPECT_NE(run.Err.find("--camera"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(refused));
  EXPECT_FALSE(fs::exists(folder / "refused.png"));
}

} // namespace
