// foldfree transform-points: maps landmark/point files through a map saved by `foldfree warp --transform`, an ITK
// transform file or a displacement field.
#include "ffTransformPointsCommand.h"
#include "ffFileExtension.h"
#include "ffInputFileCheck.h"
#include "ffCommand.h"
#include "ffCompositeMapJSON.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffLandmarkFileIO.h"
#include "ffReportJSON.h"
#include "ffTransformInput.h"
#include "ffVersion.h"

#include "ffCommandLine.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>

namespace foldfree
{
namespace
{
struct TransformPointsSettings
{
  std::string Transform;
  std::string Points;
  std::string Output;
  std::string Reference;
  std::string Report;
  std::string CoordinateSystemName; // "" = the output format's default
  std::string TransformixPointName{ "input" };
  bool AntsCsv{ false };
  bool Inverse{ false };
  double Tolerance{ 1e-10 };
  bool Force{ false };
  bool Quiet{ false };
};

enum class PointFormat
{
  Slicer, // .fcsv, .mrk.json: RAS or LPS, stated in the file
  LPSOnly // .csv, .txt, .pts
};

/** The output's format family from its extension (as ReadLandmarkSet/WriteLandmarkSet decide it), checked before any
 * work so that an unsupported extension fails at once. */
PointFormat
OutputFormat(const std::string & path)
{
  if (HasExtension(path, ".mrk.json") || HasExtension(path, ".fcsv"))
  {
    return PointFormat::Slicer;
  }
  if (HasExtension(path, ".csv") || HasExtension(path, ".txt") || HasExtension(path, ".pts"))
  {
    return PointFormat::LPSOnly;
  }
  throw InputError("--output '" + path +
                   "': unknown point file extension; use .fcsv or .mrk.json (3D Slicer), .csv or .txt (header x,y,z), "
                   "or .pts (elastix)");
}

template <unsigned int VDimension>
PointMatrix<VDimension>
ToMapPoints(const Eigen::MatrixXd & points, const std::string & path)
{
  PointMatrix<VDimension> result(points.rows(), VDimension);
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      result(k, d) = points(k, d);
    }
    // A 2-D map acts on the plane z = 0 of the point files' 3-D space.
    for (Eigen::Index d = VDimension; d < points.cols(); ++d)
    {
      if (std::abs(points(k, d)) > 1e-6)
      {
        std::ostringstream message;
        message << "--points '" << path << "': point " << k + 1 << " has z = " << points(k, d)
                << ", but the transform is " << VDimension << "-D (its points must lie in the plane z = 0)";
        throw InputError(message.str());
      }
    }
  }
  return result;
}

struct MappedPoints
{
  Eigen::MatrixXd Points; // #P by 3, LPS
  double MaximumDisplacement{ 0.0 };
  unsigned int Dimension{ 0 };
  std::string Description; // what the points went through
  Eigen::Index PointsOutsideField{ 0 };
  bool NumericalInverse{ false };
};

template <unsigned int VDimension>
MappedPoints
MapPoints(const TransformPointsSettings & settings, const LandmarkSet & input)
{
  CompositeMap<VDimension> map;
  try
  {
    map = ReadCompositeMap<VDimension>(settings.Transform);
  }
  catch (const InputError & error)
  {
    throw InputError(std::string("--transform ") + error.what());
  }
  const PointMatrix<VDimension> points = ToMapPoints<VDimension>(input.Points, settings.Points);
  PointMatrix<VDimension> images;
  if (settings.Inverse)
  {
    Eigen::Index failures = 0;
    images = map.InverseTransformPoints(points, settings.Tolerance, &failures);
    // A NaN residual compares as "within tolerance" in CompositeMap's block Newton pass, so count non-finite
    // preimages here too (each is a point whose inversion did not converge).
    Eigen::Index nonFinite = 0;
    for (Eigen::Index k = 0; k < images.rows(); ++k)
    {
      nonFinite += images.row(k).allFinite() ? 0 : 1;
    }
    failures = std::max(failures, nonFinite);
    if (failures > 0)
    {
      std::ostringstream message;
      message << "--inverse: " << failures << " of " << points.rows() << " points of '" << settings.Points
              << "' did not converge to the tolerance " << settings.Tolerance << " mm through '" << settings.Transform
              << "' (points far outside the region the map was computed on may have no preimage there; a larger "
                 "--tolerance may help)";
      throw InputError(message.str());
    }
  }
  else
  {
    images = map.TransformPoints(points);
    for (Eigen::Index k = 0; k < images.rows(); ++k)
    {
      if (!images.row(k).allFinite())
      {
        throw InputError("--transform '" + settings.Transform + "': maps point " + std::to_string(k + 1) + " of '" +
                         settings.Points + "' to a non-finite position");
      }
    }
  }
  MappedPoints result;
  result.Dimension = VDimension;
  result.Description = std::to_string(VDimension) + "-D FoldFree map (" + std::to_string(map.GetNumberOfSteps()) +
                       (map.GetNumberOfSteps() == 1 ? " step)" : " steps)");
  result.Points = Eigen::MatrixXd::Zero(points.rows(), 3);
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      result.Points(k, d) = images(k, d);
    }
    result.MaximumDisplacement = std::max(result.MaximumDisplacement, (images.row(k) - points.row(k)).norm());
  }
  return result;
}

MappedPoints
MapThroughITK(const TransformPointsSettings & settings, TransformInputKind kind, const LandmarkSet & input)
{
  const ITKPointMapping mapping = MapPointsThroughITKInput(
    settings.Transform, "--transform", kind, input.Points, settings.Points, settings.Inverse, settings.Tolerance);
  MappedPoints result;
  result.Points = mapping.Points;
  result.Dimension = mapping.Dimension;
  result.Description = std::to_string(mapping.Dimension) + "-D " + mapping.Description;
  result.PointsOutsideField = mapping.PointsOutsideField;
  result.NumericalInverse = mapping.NumericalInverse;
  for (Eigen::Index k = 0; k < input.Points.rows(); ++k)
  {
    result.MaximumDisplacement =
      std::max(result.MaximumDisplacement, (mapping.Points.row(k) - input.Points.row(k)).norm());
  }
  return result;
}
/** The options of `foldfree transform-points`, bound to `settings`. */
void
AddTransformPointsOptions(CLI::App & app, TransformPointsSettings & settings)
{
  app
    .add_option("-t,--transform",
                settings.Transform,
                "FoldFree JSON map (foldfree warp --transform), ITK transform file (.h5, .hdf5, .tfm, .txt, .mat) or "
                "displacement field (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr)")
    ->required();
  app
    .add_option("-p,--points",
                settings.Points,
                "Points to map: Slicer .fcsv or .mrk.json, CSV/TXT with header x,y,z[,label] (LPS mm; ANTs' x,y,z,t "
                "too), elastix .pts (point, or index with --reference), or transformix outputpoints.txt (see "
                "--transformix-point); for a 2-D transform every point must have z = 0")
    ->required();
  app
    .add_option("-o,--output",
                settings.Output,
                "Mapped points, in the format of the extension (.fcsv, .mrk.json, .csv, .txt, .pts; .pts gets "
                "physical `point` coordinates)")
    ->required();
  app.add_flag("--inverse", settings.Inverse, "Apply T^-1: map moving-space points back to fixed space");
  app
    .add_option("--transformix-point",
                settings.TransformixPointName,
                "Which point of a transformix outputpoints.txt to read: input (InputPoint, the fixed-space point "
                "transformix was given) or output (OutputPoint, its image through the elastix transform)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "input", "output" }, CLI::ignore_case));
  app.add_flag("--ants-csv",
               settings.AntsCsv,
               "Write the .csv output as ANTs' antsApplyTransformsToPoints reads it: header x,y,z,t (LPS mm; t from "
               "the input's t column, else 0), plus label only where every label is a number (automatic when the "
               "input is such a CSV)");
  app.add_option("--reference",
                 settings.Reference,
                 "Image whose grid (origin, spacing, direction) the voxel indices of a .pts `index` file refer to");
  app
    .add_option("--coordinate-system",
                settings.CoordinateSystemName,
                "What a .fcsv/.mrk.json output holds: ras (default, what 3D Slicer expects) or lps; .csv, .txt and "
                ".pts outputs always hold LPS")
    ->check(CLI::IsMember({ "lps", "ras" }, CLI::ignore_case));
  app
    .add_option("--tolerance",
                settings.Tolerance,
                "With --inverse: undo each step until the point maps to within this distance (mm) of its target")
    ->capture_default_str()
    ->check(PositiveNumber);
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: the transform and its kind, the direction, the number of points, the largest "
                 "displacement");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "Do not print the summary line");
}

/** The points of --points (a transformix file's input or output points; .pts indices on --reference's grid). */
LandmarkSet
ReadInputPoints(const TransformPointsSettings & settings)
{
  ImageGeometry geometry;
  if (!settings.Reference.empty())
  {
    geometry = ReadImageInformation(settings.Reference, "--reference").Geometry;
  }
  try
  {
    return ReadLandmarkSet(settings.Points,
                           settings.Reference.empty() ? nullptr : &geometry,
                           LowerCase(settings.TransformixPointName) == "output" ? TransformixPoint::Output
                                                                                : TransformixPoint::Input);
  }
  catch (const InputError & error)
  {
    throw InputError(std::string("--points ") + error.what());
  }
}

/** The dimension of a FoldFree JSON map (read before the points, so that a bad map is reported first); 0 for the
 * other kinds. */
unsigned int
JSONMapDimension(const TransformPointsSettings & settings, TransformInputKind kind)
{
  if (kind != TransformInputKind::CompositeMapJSON)
  {
    return 0;
  }
  try
  {
    return ReadCompositeMapInfo(settings.Transform).Dimension;
  }
  catch (const InputError & error)
  {
    throw InputError(std::string("--transform ") + error.what());
  }
}

/** Maps the points through the kind of transform --transform holds. */
MappedPoints
MapInputPoints(const TransformPointsSettings & settings,
               TransformInputKind kind,
               unsigned int mapDimension,
               const LandmarkSet & input)
{
  if (kind != TransformInputKind::CompositeMapJSON)
  {
    return MapThroughITK(settings, kind, input);
  }
  return mapDimension == 2 ? MapPoints<2>(settings, input) : MapPoints<3>(settings, input);
}

/** The mapped points with the input's labels, and ANTs' t column where the output is a CSV that carries it. */
LandmarkSet
OutputPoints(const TransformPointsSettings & settings, const LandmarkSet & input, const MappedPoints & mapped)
{
  LandmarkSet output;
  output.Points = mapped.Points;
  output.Labels = input.Labels;
  // ANTs' t column goes through unchanged (antsApplyTransformsToPoints does the same in 2-D and 3-D).
  const bool csvOutput = HasExtension(settings.Output, ".csv") || HasExtension(settings.Output, ".txt");
  if (csvOutput && input.Times.size() == input.Points.rows())
  {
    output.Times = input.Times;
  }
  else if (settings.AntsCsv)
  {
    output.Times = Eigen::VectorXd::Zero(input.Points.rows());
  }
  return output;
}

/** The report (Documentation/foldfree-report.schema.json): the envelope and what the points went through. */
nlohmann::json
TransformPointsReport(const TransformPointsSettings & settings,
                      TransformInputKind kind,
                      const MappedPoints & mapped,
                      Eigen::Index points,
                      CoordinateSystem system)
{
  nlohmann::json report = ReportEnvelope("transform-points", VersionString());
  report["inputs"] = { { "transform", settings.Transform },
                       { "points", settings.Points },
                       { "reference",
                         settings.Reference.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Reference) } };
  report["outputs"] = { { "points", settings.Output } };
  report["transform_kind"] = TransformInputKindName(kind);
  report["transform"] = mapped.Description;
  report["dimension"] = mapped.Dimension;
  report["direction"] = settings.Inverse ? "inverse" : "forward";
  report["numerical_inverse"] = mapped.NumericalInverse;
  report["inverse_tolerance"] = settings.Inverse ? nlohmann::json(settings.Tolerance) : nlohmann::json(nullptr);
  report["points"] = points;
  report["points_outside_field"] = mapped.PointsOutsideField;
  report["max_displacement"] = ReportNumber(mapped.MaximumDisplacement);
  report["coordinate_system"] = system == CoordinateSystem::RAS ? "RAS" : "LPS";
  return report;
}

void
PrintTransformPointsSummary(std::ostream & out,
                            std::ostream & err,
                            const TransformPointsSettings & settings,
                            const LandmarkSet & input,
                            const LandmarkSet & output,
                            const MappedPoints & mapped,
                            CoordinateSystem system)
{
  if (!settings.Quiet)
  {
    out << "foldfree transform-points: " << input.Points.rows() << (input.Points.rows() == 1 ? " point" : " points")
        << " mapped " << (settings.Inverse ? "through the inverse (moving -> fixed)" : "forward (fixed -> moving)")
        << " by the " << mapped.Description << " '" << settings.Transform << "'"
        << (mapped.NumericalInverse ? " (inverted per point by Newton's method)" : "") << "; max displacement "
        << std::setprecision(4) << mapped.MaximumDisplacement << " mm; wrote '" << settings.Output << "' ("
        << (system == CoordinateSystem::RAS ? "RAS" : "LPS") << (output.Times.size() != 0 ? ", ANTs x,y,z,t" : "")
        << ")\n";
  }
  // Warnings, also with --quiet.
  if (mapped.PointsOutsideField > 0)
  {
    err << "foldfree transform-points: note: " << mapped.PointsOutsideField << " of " << input.Points.rows()
        << " points of '" << settings.Points
        << "' lie outside the displacement field's grid, where the displacement is 0 (as in ITK and ANTs)\n";
  }
  const bool labelsLeftOut =
    output.Times.size() != 0 && !LabelsAreNumbers(output.Labels) &&
    std::any_of(output.Labels.begin(), output.Labels.end(), [](const std::string & label) { return !label.empty(); });
  if (labelsLeftOut)
  {
    err << "foldfree transform-points: note: the labels were left out of the ANTs CSV '" << settings.Output
        << "' (ANTs reads numeric columns only)\n";
  }
}
} // namespace

int
RunTransformPointsCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  TransformPointsSettings settings;
  CLI::App app{
    "Map points through a transform saved by `foldfree warp --transform T.json` (Documentation/TransformFile.md),\n"
    "an ITK transform file (.h5, .tfm, .txt, .mat: affine, BSpline, displacement field, composite, FoldFree's\n"
    "FoldoverFreeRBFTransform; what ANTs and Slicer write) or a displacement field image (.nii, .nii.gz, .mha, .mhd,\n"
    ".nrrd: u(x) = T(x) - x in LPS mm, ITK/ANTs/Slicer/FoldFree, linear interpolation, u = 0 outside its grid),\n"
    "or through its inverse. The kind is recognised from the file's content and extension.\n"
    "Direction: T follows ITK's convention, it maps fixed-space (output-grid) points to moving-space points, so a\n"
    "fixed landmark goes to its moving landmark. --inverse maps moving-space points back to fixed space (the steps\n"
    "are undone last to first, each by Newton's method to --tolerance; ITK transforms use their own inverse where\n"
    "they have one (affine), fields and the rest are inverted per point by Newton's method on T(x) = y; points that\n"
    "do not converge are an error naming them, and nothing is written).\n"
    "Coordinates are ITK physical space (LPS, mm) inside; Slicer .fcsv/.mrk.json files are read as RAS unless their\n"
    "header says LPS. Labels are kept, in the same order.",
    "foldfree transform-points"
  };
  AddTransformPointsOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }

  return RunReportingErrors(
    "transform-points",
    err,
    [&]() -> int
    {
      const auto start = std::chrono::steady_clock::now();
      const PointFormat format = OutputFormat(settings.Output);
      const std::string systemName = LowerCase(settings.CoordinateSystemName);
      if (format == PointFormat::LPSOnly && systemName == "ras")
      {
        err << "foldfree transform-points: --coordinate-system ras: the output '" << settings.Output
            << "' is a .csv/.txt/.pts file, which holds LPS points only; write .fcsv or .mrk.json for RAS\n";
        return ExitUsage;
      }
      const CoordinateSystem system =
        format == PointFormat::Slicer && systemName != "lps" ? CoordinateSystem::RAS : CoordinateSystem::LPS;
      if (settings.AntsCsv && !HasExtension(settings.Output, ".csv"))
      {
        err << "foldfree transform-points: --ants-csv: the output '" << settings.Output
            << "' is not a .csv file; ANTs' point CSV needs the extension .csv\n";
        return ExitUsage;
      }
      CheckOutputPath(settings.Output, settings.Force, "--output");
      if (!settings.Report.empty())
      {
        CheckOutputPath(settings.Report, settings.Force, "--report");
      }
      CheckDistinctPaths({ settings.Transform, settings.Points, settings.Reference },
                         { settings.Output, settings.Report });
      const TransformInputKind kind = DetectTransformInputKind(settings.Transform, "--transform");
      const unsigned int mapDimension = JSONMapDimension(settings, kind);
      const LandmarkSet input = ReadInputPoints(settings);
      const MappedPoints mapped = MapInputPoints(settings, kind, mapDimension, input);
      const LandmarkSet output = OutputPoints(settings, input, mapped);
      // WriteLandmarkSet validates everything first and writes through a temporary file it renames into place, so a
      // failure leaves no file (and its messages name the real path, not a staged one).
      StagedOutputs staged;
      if (!settings.Report.empty())
      {
        nlohmann::json report = TransformPointsReport(settings, kind, mapped, input.Points.rows(), system);
        report["seconds"] = { { "total", SecondsSince(start) } };
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      WriteLandmarkSet(settings.Output, output, system);
      staged.Commit();
      PrintTransformPointsSummary(out, err, settings, input, output, mapped, system);
      return ExitSuccess;
    });
}

} // namespace foldfree
