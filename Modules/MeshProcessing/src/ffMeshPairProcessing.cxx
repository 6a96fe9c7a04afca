#include "ffMeshPairProcessing.h"
#include "ffElapsedSeconds.h"

#include "ffFoldoverFreeDeformation.h"
#include "ffInputError.h"
#include "ffLandmarkFileIO.h"
#include "ffSurfaceIO.h"
#include "ffTriangleMeshTopology.h"

#include <chrono>
#include <cmath>

namespace foldfree
{
nlohmann::json
ToJSON(const TriangleQuality & quality)
{
  return { { "min_angle_degrees", quality.MinimumAngle },
           { "share_below_15_degrees", quality.ShareBelow15Degrees },
           { "mean_aspect_ratio", quality.MeanAspectRatio },
           { "max_aspect_ratio", quality.MaximumAspectRatio } };
}

nlohmann::json
MeshPairDeformation::ToJSON() const
{
  return { { "landmark_file", LandmarkFile },
           { "landmarks", Landmarks },
           { "iteration_count", Iterations },
           { "max_residual", Residual },
           { "min_det_j_vertices", MinimumVertexDeterminant },
           { "rerouted_pairs", ReroutedPairs } };
}

MeshPair
ReadMeshPair(const MeshPairFiles & files)
{
  if (files.After.empty() == files.Landmarks.empty())
  {
    throw InputError("give the deformed mesh with --after, or the landmarks that make it with --landmarks");
  }
  MeshPair pair;
  pair.Before = ReadSurface(files.Before);
  const TriangleMatrix & triangles = pair.Before.Triangles;
  pair.BoundaryLoops = BoundaryLoops(triangles, pair.Before.Vertices.rows(), "--before '" + files.Before + "'").size();
  pair.After.Triangles = triangles;
  if (!files.After.empty())
  {
    const TriangleSurface after = ReadSurface(files.After);
    if (pair.Before.Vertices.rows() != after.Vertices.rows() || triangles.rows() != after.Triangles.rows() ||
        triangles != after.Triangles)
    {
      throw InputError("--before '" + files.Before + "' and --after '" + files.After + "': different connectivity (" +
                       std::to_string(pair.Before.Vertices.rows()) + " vs " + std::to_string(after.Vertices.rows()) +
                       " vertices, " + std::to_string(triangles.rows()) + " vs " +
                       std::to_string(after.Triangles.rows()) +
                       " triangles; the triangles must be the same, in the same order)");
    }
    pair.After.Vertices = after.Vertices;
    return pair;
  }
  const LandmarkPairs landmarks = ReadLandmarkPairs(files.Landmarks);
  if (landmarks.Fixed.cols() != 3)
  {
    throw InputError("--landmarks '" + files.Landmarks + "': the mesh is 3-D, the landmarks are not");
  }
  const PointMatrix<3> source = landmarks.Fixed;
  const PointMatrix<3> target = landmarks.Moving;
  const DeformationResult<3> deformation = DeformFoldoverFree<3>(pair.Before.Vertices, source, target);
  if (!deformation.Converged || !deformation.LogJacobianDeterminant.allFinite())
  {
    throw InputError("--landmarks '" + files.Landmarks + "': the foldover-free map of --before '" + files.Before +
                     "' did not reach the landmarks (" + deformation.StopReason + ", largest residual " +
                     std::to_string(deformation.Residual) + ")");
  }
  pair.After.Vertices = deformation.Positions;
  MeshPairDeformation made;
  made.LandmarkFile = files.Landmarks;
  made.Landmarks = landmarks.Fixed.rows();
  made.Iterations = deformation.Iterations.size();
  made.Residual = deformation.Residual;
  made.MinimumVertexDeterminant = deformation.MinimumJacobianDeterminant();
  made.ReroutedPairs = deformation.ReroutedPairs;
  pair.Deformation = made;
  return pair;
}

MeshPairPartition
PartitionMeshPair(const MeshPair & pair, const PartitionOptions & options)
{
  MeshPairPartition result;
  result.Options = options;
  const auto start = std::chrono::steady_clock::now();
  result.Partition = PartitionAndRefine(pair.Before.Vertices, pair.After.Vertices, pair.Before.Triangles, options);
  result.Seconds = SecondsSince(start);
  for (Eigen::Index f = 0; f < result.Partition.Label.size(); ++f)
  {
    result.StretchFaces += result.Partition.Label(f) > 0;
    result.CompressionFaces += result.Partition.Label(f) < 0;
  }
  result.UndeformedFaces = int(result.Partition.Label.size()) - result.StretchFaces - result.CompressionFaces;
  return result;
}

TriangleSurface
MeshPairPartition::LabelledSurface(const TriangleSurface & before) const
{
  TriangleSurface labelled;
  labelled.Vertices = before.Vertices;
  labelled.Triangles = before.Triangles;
  labelled.CellData.push_back({ "Region", Partition.Region.cast<double>() });
  labelled.CellData.push_back({ "Label", Partition.Label.cast<double>() });
  labelled.CellData.push_back({ "DetA", Partition.Attribute });
  return labelled;
}

nlohmann::json
MeshPairPartition::ToJSON() const
{
  std::vector<int> regionFaces(std::size_t(Partition.Regions), 0);
  std::vector<int> regionLabel(std::size_t(Partition.Regions), 0);
  std::vector<double> regionSum(std::size_t(Partition.Regions), 0.0);
  for (Eigen::Index f = 0; f < Partition.Region.size(); ++f)
  {
    const auto r = std::size_t(Partition.Region(f));
    ++regionFaces[r];
    regionLabel[r] = Partition.Label(f);
    regionSum[r] += Partition.Attribute(f);
  }
  nlohmann::json regions = nlohmann::json::array();
  for (std::size_t r = 0; r < regionFaces.size(); ++r)
  {
    regions.push_back({ { "region", r },
                        { "faces", regionFaces[r] },
                        { "label", regionLabel[r] },
                        { "mean_det_a", regionFaces[r] > 0 ? regionSum[r] / regionFaces[r] : 0.0 } });
  }
  nlohmann::json refinements = nlohmann::json::array();
  for (const RegionPairRefinement & pair : Partition.Refinements)
  {
    refinements.push_back({ { "a", pair.A },
                            { "b", pair.B },
                            { "applied", pair.Applied },
                            { "length_before", pair.LengthBefore },
                            { "length_after", pair.LengthAfter },
                            { "edges_before", pair.EdgesBefore },
                            { "edges_after", pair.EdgesAfter } });
  }
  const bool any = Partition.Attribute.size() > 0;
  return { { "regions", Partition.Regions },
           { "stretch_faces", StretchFaces },
           { "compression_faces", CompressionFaces },
           { "undeformed_faces", UndeformedFaces },
           { "min_det_a", any ? Partition.Attribute.minCoeff() : 1.0 },
           { "max_det_a", any ? Partition.Attribute.maxCoeff() : 1.0 },
           { "options",
             { { "stop_ratio", Options.StopRatio },
               { "min_region_faces", Options.MinimumRegionFaces },
               { "band", Options.NoDeformationBand },
               { "refinement_rings", Options.RefinementRings } } },
           { "region_records", regions },
           { "refinements", refinements } };
}

TriangleMeshSmoothing
SmoothTriangleMesh(const PointMatrix<3> & vertices,
                   const TriangleMatrix & triangles,
                   const TriangleMeshSmoothingSettings & settings)
{
  TriangleMeshSmoothing result;
  result.Method = settings.Tangent ? "tangent" : "curvature-flow";
  result.Before = ComputeTriangleQuality(vertices, triangles);
  result.VolumeBefore = SignedVolume(vertices, triangles);
  const auto start = std::chrono::steady_clock::now();
  if (settings.Tangent)
  {
    TangentPlaneSmoothingOptions options;
    options.MaximumIterations = settings.Iterations.value_or(options.MaximumIterations);
    options.StepLength = settings.StepLength.value_or(options.StepLength);
    options.QualityGuard = settings.QualityGuard;
    result.StepLength = options.StepLength;
    result.IterationLimit = options.MaximumIterations;
    result.QualityGuard = settings.QualityGuard;
    result.Smoothing = TangentPlaneSmoothing(vertices, triangles, options);
  }
  else
  {
    CurvatureFlowOptions options;
    options.Steps = settings.Iterations.value_or(options.Steps);
    options.StepLength = settings.StepLength.value_or(options.StepLength);
    result.StepLength = options.StepLength;
    result.IterationLimit = options.Steps;
    result.Smoothing = CurvatureFlowSmoothing(vertices, triangles, options);
  }
  result.Seconds = SecondsSince(start);
  result.After = ComputeTriangleQuality(result.Smoothing.Vertices, triangles);
  result.VolumeAfter = SignedVolume(result.Smoothing.Vertices, triangles);
  result.VolumeChange =
    result.VolumeBefore != 0.0 ? (result.VolumeAfter - result.VolumeBefore) / std::abs(result.VolumeBefore) : 0.0;
  result.MeanNormalMovement = MeanNormalMovement(vertices, result.Smoothing.Vertices, triangles);
  return result;
}

nlohmann::json
TriangleMeshSmoothing::ToJSON() const
{
  return { { "method", Method },
           { "lambda", StepLength },
           { "iteration_limit", IterationLimit },
           { "iteration_count", Smoothing.Iterations },
           { "quality_guard", QualityGuard },
           { "last_relative_move", Smoothing.LastRelativeMove },
           { "quality_before", foldfree::ToJSON(Before) },
           { "quality_after", foldfree::ToJSON(After) },
           { "volume_before", VolumeBefore },
           { "volume_after", VolumeAfter },
           { "volume_change", VolumeChange },
           { "mean_normal_movement", MeanNormalMovement } };
}

MeshPairSkinSliding
SkinSlideMeshPair(const MeshPair & pair, SkinSlidingMethod method, const SkinSlidingOptions & options)
{
  MeshPairSkinSliding result;
  result.Method = method;
  result.Options = options;
  result.Positions =
    SkinSlide(pair.Before.Vertices, pair.After.Vertices, pair.Before.Triangles, method, result.Report, options);
  return result;
}

TriangleSurface
MeshPairSkinSliding::SlidSurface(const TriangleMatrix & triangles) const
{
  TriangleSurface slid;
  slid.Vertices = Positions;
  slid.Triangles = triangles;
  slid.CellData.push_back({ "Region", Report.Partition.Region.cast<double>() });
  slid.CellData.push_back({ "Label", Report.Partition.Label.cast<double>() });
  return slid;
}

nlohmann::json
MeshPairSkinSliding::ToJSON() const
{
  return { { "method", Method == SkinSlidingMethod::GraphLaplacian ? "graph-laplacian" : "linear-interpolation" },
           { "smoothing_iterations", Options.Smoothing.MaximumIterations },
           { "regions_separately", Options.SmoothRegionsSeparately },
           { "resample", Options.ResampleByEmbedding ? "embedding" : "identity" },
           { "normal_detail_only", Options.NormalDetailOnly },
           { "resampled_patches", Report.ResampledPatches },
           { "identity_patches", Report.IdentityPatches },
           { "circle_embedded_patches", Report.CircleEmbeddedPatches },
           { "regions", Report.Regions },
           { "deformed_regions", Report.DeformedRegions },
           { "deformed_faces", Report.DeformedFaces },
           { "moved_vertices", Report.MovedVertices },
           { "quality_before", foldfree::ToJSON(Report.Before) },
           { "quality_after", foldfree::ToJSON(Report.After) },
           { "detail_error", Report.DetailError },
           { "volume_change", Report.VolumeChange },
           { "mean_surface_distance", Report.MeanSurfaceDistance },
           { "max_surface_distance", Report.MaximumSurfaceDistance },
           { "flipped_faces", Report.FlippedFaces } };
}

} // namespace foldfree
