#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <string>

namespace foldfree
{

/** The options of `foldfree warp`, shared by the dense (ITK image) and the sparse (.vdb) path. */
struct WarpSettings
{
  std::string Moving;
  std::string Reference;
  std::string Landmarks;
  std::string FixedLandmarks;
  std::string MovingLandmarks;
  std::string Output;
  std::string DisplacementField;
  std::string InverseDisplacementField;
  std::string Jacobian;
  std::string Transform;
  /** The field as an itk::DisplacementFieldTransform .h5 (Slicer, ANTs), and its inverse on the moving grid. */
  std::string DisplacementTransform;
  std::string InverseDisplacementTransform;
  std::string Report;
  /** The grid of a .vdb --moving file (default: its first grid). */
  std::string Grid;
  std::string Snapshots;
  /** The self-contained HTML page of the run (3-D dense warps). */
  std::string QCReport;
  double SnapshotThreshold{ std::numeric_limits<double>::quiet_NaN() };
  std::string Kernel{ "biharmonic" };
  std::string Interpolation{ "linear" };
  std::optional<double> Tolerance;
  double SafetyFactor{ 0.9 };
  unsigned int MaximumIterations{ 200 };
  bool NoReroute{ false };
  bool PairByOrder{ false };
  std::string DigitalDiffeomorphism{ "repair" };
  double MaximumDistortion{ std::numeric_limits<double>::infinity() };
  bool NoCertificate{ false };
  double DefaultValue{ 0.0 };
  unsigned int Threads{ 0 };
  bool Force{ false };
  bool Quiet{ false };
};

/** The envelope of a warp's report (Documentation/foldfree-report.schema.json), dense or sparse: inputs (moving,
 * reference, the landmark files) and outputs (null where not asked for), and the interpolation. */
nlohmann::json
WarpReportEnvelope(const WarpSettings & settings, const std::string & fixedSource, const std::string & movingSource);

} // namespace foldfree
