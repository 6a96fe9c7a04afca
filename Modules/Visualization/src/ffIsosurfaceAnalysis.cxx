#include "ffIsosurfaceAnalysis.h"
#include "ffElapsedSeconds.h"

#include "ffInputError.h"

#include <chrono>
#include <cmath>
#include <sstream>

namespace foldfree
{
nlohmann::json
ToJSON(const SurfaceCheckReport & check)
{
  return { { "vertices", check.Vertices },
           { "triangles", check.Triangles },
           { "edges", check.Edges },
           { "components", check.Components },
           { "euler_characteristic", check.EulerCharacteristic },
           { "boundary_edges", check.BoundaryEdges },
           { "non_manifold_edges", check.NonManifoldEdges },
           { "degenerate_triangles", check.DegenerateTriangles },
           { "closed", check.Closed },
           { "consistently_oriented", check.ConsistentlyOriented },
           { "self_intersecting_pairs", check.SelfIntersectingPairs } };
}

nlohmann::json
IsosurfaceAnalysis::ToJSON() const
{
  nlohmann::json json = foldfree::ToJSON(Check);
  json["label"] = Label ? nlohmann::json(*Label) : nlohmann::json(nullptr);
  json["threshold"] = Threshold ? nlohmann::json(*Threshold) : nlohmann::json(nullptr);
  json["smooth_iterations"] = SmoothIterations;
  json["enclosed_volume"] = EnclosedVolume;
  if (Scalars.size() > 0)
  {
    json["color_by"] = { { "min", Scalars.minCoeff() },
                         { "max", Scalars.maxCoeff() },
                         { "vertices_at_or_below_0", (Scalars.array() <= 0.0).count() } };
  }
  else
  {
    json["color_by"] = nullptr;
  }
  return json;
}

IsosurfaceAnalysis
AnalyzeIsosurface(const ScalarVolume & volume,
                  const ScalarVolume & colour,
                  const std::string & colourName,
                  const IsosurfaceSettings & settings,
                  const std::string & context)
{
  IsosurfaceAnalysis analysis;
  analysis.Label = settings.Label;
  analysis.Threshold = settings.Threshold;
  analysis.SmoothIterations = settings.SmoothIterations;
  const auto extractStart = std::chrono::steady_clock::now();
  std::ostringstream what;
  try
  {
    if (settings.Label)
    {
      what << "label " << *settings.Label;
      analysis.Surface = ExtractLabelSurface(volume, *settings.Label);
    }
    else
    {
      what << "threshold " << settings.Threshold.value_or(0.0);
      analysis.Surface = ExtractIsosurface(volume, settings.Threshold.value_or(0.0));
    }
    if (settings.SmoothIterations > 0)
    {
      analysis.Surface = SmoothSurface(analysis.Surface, static_cast<int>(settings.SmoothIterations));
    }
  }
  catch (const InputError & error)
  {
    throw InputError(context + " (" + what.str() + "): " + error.what());
  }
  analysis.What = what.str();
  analysis.ExtractSeconds = SecondsSince(extractStart);
  if (!colour.Values.empty())
  {
    analysis.Scalars = SampleVolume(colour, analysis.Surface.Vertices, 0.0);
    analysis.Surface.PointData.push_back(NamedArray{ colourName, analysis.Scalars });
  }
  const auto checkStart = std::chrono::steady_clock::now();
  analysis.Check = CheckSurface(analysis.Surface, true);
  analysis.CheckSeconds = SecondsSince(checkStart);
  analysis.EnclosedVolume = SignedVolume(analysis.Surface);
  return analysis;
}

bool
SameVolumeGrid(const ScalarVolume & a, const ScalarVolume & b)
{
  return a.Size == b.Size && a.Origin.isApprox(b.Origin, 1e-6) && a.Spacing.isApprox(b.Spacing, 1e-6) &&
         a.Direction.isApprox(b.Direction, 1e-6);
}

void
WriteOrthogonalSlicePNGs(const ScalarVolume & volume,
                         const ScalarVolume & overlay,
                         const PointMatrix<3> & landmarks,
                         const SliceImageOptions & options,
                         const std::array<std::string, 3> & paths)
{
  const Eigen::RowVector3d centre =
    landmarks.rows() > 0 ? Eigen::RowVector3d(landmarks.colwise().mean()) : Eigen::RowVector3d::Constant(std::nan(""));
  const SliceOrientation orientations[] = { SliceOrientation::Axial,
                                            SliceOrientation::Coronal,
                                            SliceOrientation::Sagittal };
  for (std::size_t k = 0; k < 3; ++k)
  {
    SliceImageOptions slice = options;
    slice.Orientation = orientations[k];
    // The slice's normal axis: z for axial, y for coronal, x for sagittal.
    slice.Position = centre(int(2 - k));
    WriteSlicePNG(volume, overlay, landmarks, slice, paths[k]);
  }
}

} // namespace foldfree
