// Transform inputs from anywhere: FoldFree JSON maps, ITK transform files, displacement field images.
#include "ffITKTransformInput.h"
#include "ffCompositeMapJSON.h"
#include "ffFileExtension.h"
#include "ffImageFileIO.h"
#include "ffImageVoxelCentres.h"
#include "ffInputError.h"
#include "ffInputFileCheck.h"

#include "itkCompositeTransform.h"
#include "itkDisplacementFieldTransform.h"
#include "itkFoldoverFreeTransformFactory.h"
#include "itkMetaDataObject.h"
#include "itkTransformFileReader.h"

#include <Eigen/LU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace foldfree
{
namespace
{
constexpr const char * SupportedKinds =
  "FoldFree's JSON map (.json, foldfree warp --transform), an ITK transform file (.h5, .hdf5, .tfm, .txt, .mat) or a "
  "displacement field image (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr)";

[[noreturn]] void
Fail(const std::string & option, const std::string & path, const std::string & what)
{
  throw InputError(option + " '" + path + "': " + what);
}

bool
IsFieldImageName(const std::string & path)
{
  for (const char * extension : { ".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr" })
  {
    if (HasExtension(path, extension))
    {
      return true;
    }
  }
  return false;
}

/** The first bytes of `path` (the kinds are told apart by their beginnings). */
std::string
FileStart(const std::string & path, std::size_t bytes)
{
  std::ifstream file(path, std::ios::binary);
  std::string start(bytes, '\0');
  file.read(start.data(), static_cast<std::streamsize>(bytes));
  start.resize(static_cast<std::size_t>(std::max<std::streamsize>(file.gcount(), 0)));
  return start;
}

template <unsigned int VDimension>
using TransformType = itk::Transform<double, VDimension, VDimension>;

template <unsigned int VDimension>
using FieldImageType = itk::Image<itk::Vector<double, VDimension>, VDimension>;

template <unsigned int VDimension>
using FieldTransformType = itk::DisplacementFieldTransform<double, VDimension>;

template <unsigned int VDimension>
using CompositeType = itk::CompositeTransform<double, VDimension>;

template <unsigned int VDimension>
using MatrixType = Eigen::Matrix<double, VDimension, VDimension>;

/** The transforms a composite holds, flattened, in the order they are applied (the last added first, as
 * CompositeTransform::TransformPoint does). */
template <unsigned int VDimension>
void
AppliedParts(const TransformType<VDimension> * transform, std::vector<const TransformType<VDimension> *> & parts)
{
  if (const auto * composite = dynamic_cast<const CompositeType<VDimension> *>(transform))
  {
    for (auto n = composite->GetNumberOfTransforms(); n-- > 0;)
    {
      AppliedParts<VDimension>(composite->GetNthTransformConstPointer(n), parts);
    }
    return;
  }
  parts.push_back(transform);
}

template <unsigned int VDimension>
std::string
Describe(const TransformType<VDimension> * transform)
{
  std::vector<const TransformType<VDimension> *> parts;
  AppliedParts<VDimension>(transform, parts);
  std::string text = transform->GetTransformTypeAsString();
  if (parts.size() != 1 || parts[0] != transform)
  {
    text += " of " + std::to_string(parts.size()) + " (applied first to last:";
    for (const auto * part : parts)
    {
      text += " " + part->GetTransformTypeAsString();
    }
    text += ")";
  }
  return text;
}

template <unsigned int VDimension>
std::string
DescribeField(const FieldImageType<VDimension> * field)
{
  std::ostringstream text;
  text << "displacement field ";
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    text << (d ? " x " : "") << field->GetLargestPossibleRegion().GetSize()[d];
  }
  text << ", spacing ";
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    text << (d ? " x " : "") << field->GetSpacing()[d];
  }
  text << " mm";
  return text.str();
}

/** True when every applied part has a Jacobian of its own: not a displacement field or BSpline (ITK 5.2's BSpline
 * throws), and ComputeJacobianWithRespectToPosition does not throw at `probe`. */
template <unsigned int VDimension>
bool
HasAnalyticJacobian(const TransformType<VDimension> * transform,
                    const typename TransformType<VDimension>::InputPointType & probe)
{
  std::vector<const TransformType<VDimension> *> parts;
  AppliedParts<VDimension>(transform, parts);
  using Category = itk::TransformBaseTemplateEnums::TransformCategory;
  typename TransformType<VDimension>::InputPointType point = probe;
  for (const auto * part : parts)
  {
    const Category category = part->GetTransformCategory();
    if (category == Category::DisplacementField || category == Category::BSpline || category == Category::VelocityField)
    {
      return false;
    }
    try
    {
      typename TransformType<VDimension>::JacobianPositionType jacobian;
      part->ComputeJacobianWithRespectToPosition(point, jacobian);
    }
    catch (const itk::ExceptionObject &)
    {
      return false;
    }
    point = part->TransformPoint(point);
  }
  return true;
}

/** dT/dx at `x` by the chain rule over the applied parts (HasAnalyticJacobian must hold). */
template <unsigned int VDimension>
MatrixType<VDimension>
AnalyticJacobian(const std::vector<const TransformType<VDimension> *> & parts,
                 const typename TransformType<VDimension>::InputPointType & x)
{
  MatrixType<VDimension> total = MatrixType<VDimension>::Identity();
  typename TransformType<VDimension>::InputPointType point = x;
  for (const auto * part : parts)
  {
    typename TransformType<VDimension>::JacobianPositionType jacobian;
    part->ComputeJacobianWithRespectToPosition(point, jacobian);
    MatrixType<VDimension> step;
    for (unsigned int r = 0; r < VDimension; ++r)
    {
      for (unsigned int c = 0; c < VDimension; ++c)
      {
        step(r, c) = jacobian(r, c);
      }
    }
    total = step * total;
    point = part->TransformPoint(point);
  }
  return total;
}

/** Points of `transform`'s displacement fields outside their grids (where ITK's displacement is 0); a point counts
 * once. */
template <unsigned int VDimension>
bool
OutsideSomeField(const TransformType<VDimension> * transform,
                 const typename TransformType<VDimension>::InputPointType & x)
{
  std::vector<const TransformType<VDimension> *> parts;
  AppliedParts<VDimension>(transform, parts);
  typename TransformType<VDimension>::InputPointType point = x;
  bool outside = false;
  for (const auto * part : parts)
  {
    if (const auto * field = dynamic_cast<const FieldTransformType<VDimension> *>(part))
    {
      const auto * interpolator = field->GetInterpolator();
      outside = outside || (interpolator != nullptr && !interpolator->IsInsideBuffer(point));
    }
    point = part->TransformPoint(point);
  }
  return outside;
}

template <unsigned int VDimension>
using VectorType = Eigen::Matrix<double, VDimension, 1>;

template <unsigned int VDimension>
VectorType<VDimension>
Apply(const TransformType<VDimension> & transform, const VectorType<VDimension> & x)
{
  typename TransformType<VDimension>::InputPointType point;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    point[d] = x[d];
  }
  const auto image = transform.TransformPoint(point);
  VectorType<VDimension> result;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    result[d] = image[d];
  }
  return result;
}

/** Solves T(x) = y by damped Newton iteration: the Jacobian by central differences (step 1e-4 mm; exact within a cell
 * of a linearly interpolated field), each step halved until the residual decreases. Starts from x = y - (T(y) - y)
 * (the inverse of a small displacement) or x = y, whichever has the smaller residual. */
template <unsigned int VDimension>
bool
InvertPoint(const TransformType<VDimension> & transform,
            const VectorType<VDimension> & y,
            double tolerance,
            VectorType<VDimension> & x)
{
  const VectorType<VDimension> atY = Apply<VDimension>(transform, y);
  x = 2.0 * y - atY;
  VectorType<VDimension> residual = Apply<VDimension>(transform, x) - y;
  if (!(residual.norm() < (atY - y).norm()))
  {
    x = y;
    residual = atY - y;
  }
  constexpr double step = 1e-4;
  for (int iteration = 0; iteration < 200; ++iteration)
  {
    const double norm = residual.norm();
    if (!std::isfinite(norm))
    {
      return false;
    }
    if (norm <= tolerance)
    {
      return true;
    }
    MatrixType<VDimension> jacobian;
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      VectorType<VDimension> offset = VectorType<VDimension>::Zero();
      offset[c] = step;
      jacobian.col(c) =
        (Apply<VDimension>(transform, x + offset) - Apply<VDimension>(transform, x - offset)) / (2 * step);
    }
    const Eigen::PartialPivLU<MatrixType<VDimension>> lu(jacobian);
    VectorType<VDimension> direction = -residual; // a fixed-point step where the Jacobian is singular
    if (jacobian.allFinite() && std::abs(jacobian.determinant()) > 1e-12)
    {
      direction = lu.solve(-residual);
    }
    bool accepted = false;
    for (double length = 1.0; length > 1e-6 && !accepted; length *= 0.5)
    {
      const VectorType<VDimension> candidate = x + length * direction;
      const VectorType<VDimension> candidateResidual = Apply<VDimension>(transform, candidate) - y;
      if (candidateResidual.norm() < norm)
      {
        x = candidate;
        residual = candidateResidual;
        accepted = true;
      }
    }
    if (!accepted)
    {
      return false;
    }
  }
  return residual.norm() <= tolerance;
}

/** ITK's text transform reader takes a "Parameters:" line with too few or too many numbers without complaint (the
 * transform keeps its defaults), so the counts of an Insight text file are checked against the transforms read. */
void
CheckTextParameterCounts(const std::string & path,
                         const std::string & option,
                         const itk::TransformFileReaderTemplate<double>::TransformListType & list)
{
  std::ifstream file(path);
  std::string line;
  std::vector<std::size_t> parameterCounts;
  std::vector<std::size_t> fixedCounts;
  while (std::getline(file, line))
  {
    const auto count = [&line](std::size_t from)
    {
      std::istringstream numbers(line.substr(from));
      std::size_t n = 0;
      std::string token;
      while (numbers >> token)
      {
        ++n;
      }
      return n;
    };
    if (line.rfind("Parameters:", 0) == 0)
    {
      parameterCounts.push_back(count(11));
    }
    else if (line.rfind("FixedParameters:", 0) == 0)
    {
      fixedCounts.push_back(count(16));
    }
  }
  if (parameterCounts.size() != list.size())
  {
    return; // not the layout ITK writes; the reader has checked what it could
  }
  std::size_t index = 0;
  for (const auto & transform : list)
  {
    const bool composite = transform->GetTransformTypeAsString().find("CompositeTransform") != std::string::npos;
    if (!composite && parameterCounts[index] != transform->GetNumberOfParameters())
    {
      Fail(option,
           path,
           "transform " + std::to_string(index) + " (" + transform->GetTransformTypeAsString() + ") has " +
             std::to_string(parameterCounts[index]) + " numbers on its Parameters line, but needs " +
             std::to_string(transform->GetNumberOfParameters()) + " (a damaged or truncated file?)");
    }
    if (!composite && index < fixedCounts.size() && fixedCounts.size() == list.size() &&
        fixedCounts[index] != transform->GetFixedParameters().Size())
    {
      Fail(option,
           path,
           "transform " + std::to_string(index) + " (" + transform->GetTransformTypeAsString() + ") has " +
             std::to_string(fixedCounts[index]) + " numbers on its FixedParameters line, but needs " +
             std::to_string(transform->GetFixedParameters().Size()) + " (a damaged or truncated file?)");
    }
    ++index;
  }
}

/** The transform of an ITK transform file: the composite when the file holds one (written first, followed by its
 * parts, which the reader has already put inside it), else its only transform; 2-D or 3-D. */
itk::TransformBaseTemplate<double>::Pointer
ReadITKTransformBase(const std::string & path, const std::string & option)
{
  RegisterTransformFileFormats();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    Fail(option, path, "cannot read the ITK transform file: " + ITKErrorMessage(error));
  }
  const auto * list = reader->GetTransformList();
  if (list == nullptr || list->empty())
  {
    Fail(option, path, "the ITK transform file holds no transform");
  }
  if (FileStart(path, 23) == "#Insight Transform File")
  {
    CheckTextParameterCounts(path, option, *list);
  }
  const itk::TransformBaseTemplate<double>::Pointer first = list->front();
  const bool composite = first->GetTransformTypeAsString().find("CompositeTransform") != std::string::npos;
  if (!composite && list->size() > 1)
  {
    Fail(option,
         path,
         "the ITK transform file holds " + std::to_string(list->size()) +
           " transforms that are not inside a CompositeTransform; write them as one composite (or apply them one file "
           "at a time)");
  }
  const unsigned int dimension = first->GetInputSpaceDimension();
  if ((dimension != 2 && dimension != 3) || first->GetOutputSpaceDimension() != dimension)
  {
    Fail(option,
         path,
         "holds " + first->GetTransformTypeAsString() + ", which maps " + std::to_string(dimension) + "-D to " +
           std::to_string(first->GetOutputSpaceDimension()) +
           "-D points; 2-D and 3-D transforms (N-D to N-D) are supported");
  }
  return first;
}

template <unsigned int VDimension>
typename TransformType<VDimension>::Pointer
AsTransform(const itk::TransformBaseTemplate<double>::Pointer & base,
            const std::string & path,
            const std::string & option)
{
  if (base->GetInputSpaceDimension() != VDimension)
  {
    Fail(option,
         path,
         "holds a " + std::to_string(base->GetInputSpaceDimension()) + "-D transform (" +
           base->GetTransformTypeAsString() + "), expected a " + std::to_string(VDimension) + "-D one");
  }
  typename TransformType<VDimension>::Pointer transform = dynamic_cast<TransformType<VDimension> *>(base.GetPointer());
  if (!transform)
  {
    Fail(option, path, "holds " + base->GetTransformTypeAsString() + ", which is not a transform of double points");
  }
  std::vector<const TransformType<VDimension> *> parts;
  AppliedParts<VDimension>(transform.GetPointer(), parts);
  for (const auto * part : parts)
  {
    const auto * fieldTransform = dynamic_cast<const FieldTransformType<VDimension> *>(part);
    if (fieldTransform != nullptr && fieldTransform->GetDisplacementField() == nullptr)
    {
      Fail(option, path, "holds a DisplacementFieldTransform without a displacement field");
    }
  }
  return transform;
}

template <unsigned int VDimension>
typename FieldImageType<VDimension>::Pointer
ReadField(const std::string & path, const std::string & option)
{
  const DisplacementFieldInformation information = ReadDisplacementFieldInformation(path, option);
  if (information.Dimension != VDimension)
  {
    Fail(option,
         path,
         "a " + std::to_string(information.Dimension) + "-D displacement field, expected a " +
           std::to_string(VDimension) + "-D one");
  }
  return ReadImage<FieldImageType<VDimension>>(path, option);
}

template <unsigned int VDimension>
ITKPointMapping
MapPoints(const typename TransformType<VDimension>::Pointer & transform,
          const std::string & path,
          const std::string & option,
          TransformInputKind kind,
          const Eigen::MatrixXd & points,
          const std::string & pointsPath,
          bool inverse,
          double tolerance)
{
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    for (Eigen::Index d = VDimension; d < points.cols(); ++d)
    {
      if (std::abs(points(k, d)) > 1e-6)
      {
        std::ostringstream message;
        message << "--points '" << pointsPath << "': point " << k + 1 << " has z = " << points(k, d)
                << ", but the transform is " << VDimension << "-D (its points must lie in the plane z = 0)";
        throw InputError(message.str());
      }
    }
  }
  ITKPointMapping result;
  result.Dimension = VDimension;
  result.Description =
    kind == TransformInputKind::DisplacementField
      ? DescribeField<VDimension>(
          dynamic_cast<const FieldTransformType<VDimension> *>(transform.GetPointer())->GetDisplacementField())
      : Describe<VDimension>(transform.GetPointer());
  typename TransformType<VDimension>::ConstPointer inverseTransform;
  if (inverse)
  {
    inverseTransform = dynamic_cast<const TransformType<VDimension> *>(transform->GetInverseTransform().GetPointer());
    result.NumericalInverse = inverseTransform.IsNull();
  }
  result.Points = Eigen::MatrixXd::Zero(points.rows(), 3);
  std::vector<Eigen::Index> failed;
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    VectorType<VDimension> x;
    typename TransformType<VDimension>::InputPointType point;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      x[d] = points(k, d);
      point[d] = points(k, d);
    }
    VectorType<VDimension> image;
    if (!inverse)
    {
      image = Apply<VDimension>(*transform, x);
      result.PointsOutsideField += OutsideSomeField<VDimension>(transform.GetPointer(), point) ? 1 : 0;
    }
    else if (inverseTransform)
    {
      image = Apply<VDimension>(*inverseTransform, x);
    }
    else if (!InvertPoint<VDimension>(*transform, x, tolerance, image))
    {
      failed.push_back(k + 1);
      continue;
    }
    if (inverse)
    {
      typename TransformType<VDimension>::InputPointType preimage;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        preimage[d] = image[d];
      }
      result.PointsOutsideField += OutsideSomeField<VDimension>(transform.GetPointer(), preimage) ? 1 : 0;
    }
    if (!image.allFinite())
    {
      throw InputError(option + " '" + path + "': maps point " + std::to_string(k + 1) + " of '" + pointsPath +
                       "' to a non-finite position");
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      result.Points(k, d) = image[d];
    }
  }
  if (!failed.empty())
  {
    std::ostringstream message;
    message << "--inverse: " << failed.size() << " of " << points.rows() << " points of '" << pointsPath
            << "' did not converge to the tolerance " << tolerance << " mm through '" << path << "' (point";
    message << (failed.size() == 1 ? " " : "s ");
    for (std::size_t i = 0; i < failed.size() && i < 10; ++i)
    {
      message << (i ? ", " : "") << failed[i];
    }
    message << (failed.size() > 10 ? ", ..." : "")
            << "; Newton's method on T(x) = y stalled: T may fold there or have no preimage; a larger --tolerance may "
               "help)";
    throw InputError(message.str());
  }
  return result;
}

template <unsigned int VDimension>
SampledTransform<VDimension>
SampleCompositeMap(const std::string & path, const std::string & option, const itk::ImageBase<VDimension> * grid)
{
  CompositeMap<VDimension> map;
  try
  {
    map = ReadCompositeMap<VDimension>(path);
  }
  catch (const InputError & error)
  {
    throw InputError(option + " " + error.what());
  }
  const PointMatrix<VDimension> centres = ImageVoxelCentres<VDimension>(grid);
  const PointMatrix<VDimension> images = map.TransformPoints(centres);
  const Eigen::VectorXd determinants = map.JacobianDeterminants(centres);
  SampledTransform<VDimension> result;
  result.Description =
    "FoldFree map of " + std::to_string(map.GetNumberOfSteps()) + (map.GetNumberOfSteps() == 1 ? " step" : " steps");
  result.Field = FieldImageType<VDimension>::New();
  result.Field->CopyInformation(grid);
  result.Field->SetRegions(grid->GetLargestPossibleRegion());
  result.Field->Allocate();
  result.AnalyticDeterminant = itk::Image<double, VDimension>::New();
  result.AnalyticDeterminant->CopyInformation(grid);
  result.AnalyticDeterminant->SetRegions(grid->GetLargestPossibleRegion());
  result.AnalyticDeterminant->Allocate();
  auto * field = result.Field->GetBufferPointer();
  auto * determinant = result.AnalyticDeterminant->GetBufferPointer();
  for (Eigen::Index row = 0; row < centres.rows(); ++row)
  {
    if (!images.row(row).allFinite() || !std::isfinite(determinants[row]))
    {
      std::ostringstream index;
      index << grid->ComputeIndex(static_cast<typename itk::ImageBase<VDimension>::OffsetValueType>(row));
      Fail(option, path, "maps the voxel " + index.str() + " of the reference grid to a non-finite point");
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      field[row][d] = images(row, d) - centres(row, d);
    }
    determinant[row] = determinants[row];
  }
  return result;
}
} // namespace

TransformInputKind
DetectTransformInputKind(const std::string & path, const std::string & option)
{
  const std::string unreadable = InputFileProblem(path);
  if (!unreadable.empty())
  {
    Fail(option, path, unreadable);
  }
  const std::string start = FileStart(path, 4096);
  if (start.compare(0, 8, "\x89HDF\r\n\x1a\n") == 0)
  {
    return TransformInputKind::ITKTransformFile;
  }
  std::size_t first = start.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  first = start.find_first_not_of(" \t\r\n", first);
  const std::string text = first == std::string::npos ? std::string() : start.substr(first);
  if (text.compare(0, 1, "{") == 0 || HasExtension(path, ".json"))
  {
    return TransformInputKind::CompositeMapJSON;
  }
  if (text.compare(0, 23, "#Insight Transform File") == 0)
  {
    return TransformInputKind::ITKTransformFile;
  }
  if (text.find("(Transform \"") != std::string::npos || text.find("(TransformParameters") != std::string::npos)
  {
    Fail(option,
         path,
         "an elastix TransformParameters file, which FoldFree does not evaluate; write its displacement field with "
         "`transformix -def all -tp " +
           path + " -out DIR` and give DIR/deformationField.nii (or .mhd) instead");
  }
  if (HasExtension(path, ".tfm") || HasExtension(path, ".txt"))
  {
    Fail(option,
         path,
         "not an ITK transform file: its first line is not '#Insight Transform File V1.0' (expected " +
           std::string(SupportedKinds) + ")");
  }
  if (HasExtension(path, ".h5") || HasExtension(path, ".hdf5") || HasExtension(path, ".hdf") ||
      HasExtension(path, ".mat"))
  {
    return TransformInputKind::ITKTransformFile;
  }
  if (IsFieldImageName(path))
  {
    return TransformInputKind::DisplacementField;
  }
  Fail(option, path, "unknown transform file kind; expected " + std::string(SupportedKinds));
}

const char *
TransformInputKindName(TransformInputKind kind)
{
  switch (kind)
  {
    case TransformInputKind::CompositeMapJSON:
      return "FoldFree JSON map";
    case TransformInputKind::ITKTransformFile:
      return "ITK transform file";
    case TransformInputKind::DisplacementField:
      return "displacement field";
  }
  return "transform";
}

void
RegisterTransformFileFormats()
{
  // ITK's transform IO factories are registered by UseITK's generated manager (Registration's ITKIOTransform*
  // components); FoldFree's own transform is not an ITK transform and needs the factory call.
  itk::RegisterFoldoverFreeTransforms();
}

DisplacementFieldInformation
ReadDisplacementFieldInformation(const std::string & path, const std::string & option)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, option);
  // NIfTI's displacement-vector intent (1006) holds RAS vectors, which ITK 5.2 reads as a scalar image; refuse it
  // rather than use the wrong numbers.
  std::string intent;
  if (itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "intent_code", intent) && intent == "1006")
  {
    Fail(option,
         path,
         "a NIfTI file with intent NIFTI_INTENT_DISPVECT (1006), whose vectors ITK 5.2 cannot read correctly; convert "
         "it to an ITK vector image (intent 1007, LPS vectors, as ANTs writes) or to .mha/.nrrd");
  }
  DisplacementFieldInformation information;
  information.Components = io->GetNumberOfComponents();
  information.ComponentTypeName = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  const unsigned int fileDimension = io->GetNumberOfDimensions();
  unsigned int dimension = fileDimension;
  // Trailing axes of length 1 (a 2-D field stored as one slice) do not count, unless the components say otherwise.
  while (dimension > 2 && dimension > information.Components && io->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  information.Dimension = dimension;
  if (information.Components == 1)
  {
    Fail(option,
         path,
         "a scalar image (" + std::to_string(fileDimension) +
           "-D, one component per voxel), not a displacement field; a field has one vector component per dimension "
           "(2 in 2-D, 3 in 3-D)");
  }
  if (dimension != 2 && dimension != 3)
  {
    Fail(option,
         path,
         "a " + std::to_string(dimension) + "-D image with " + std::to_string(information.Components) +
           " components per voxel; 2-D and 3-D displacement fields are supported");
  }
  if (information.Components != dimension)
  {
    Fail(option,
         path,
         "a " + std::to_string(dimension) + "-D image with " + std::to_string(information.Components) +
           " components per voxel; a " + std::to_string(dimension) + "-D displacement field has " +
           std::to_string(dimension) + " (u = T(x) - x in LPS mm)");
  }
  return information;
}

unsigned int
TransformInputDimension(const std::string & path, const std::string & option, TransformInputKind kind)
{
  switch (kind)
  {
    case TransformInputKind::CompositeMapJSON:
      try
      {
        return ReadCompositeMapInfo(path).Dimension;
      }
      catch (const InputError & error)
      {
        throw InputError(option + " " + error.what());
      }
    case TransformInputKind::DisplacementField:
      return ReadDisplacementFieldInformation(path, option).Dimension;
    case TransformInputKind::ITKTransformFile:
      break;
  }
  return ReadITKTransformBase(path, option)->GetInputSpaceDimension();
}

template <unsigned int VDimension>
typename itk::Transform<double, VDimension, VDimension>::Pointer
ReadTransformInput(const std::string & path, const std::string & option, TransformInputKind kind)
{
  switch (kind)
  {
    case TransformInputKind::ITKTransformFile:
      return AsTransform<VDimension>(ReadITKTransformBase(path, option), path, option);
    case TransformInputKind::DisplacementField:
    {
      auto transform = FieldTransformType<VDimension>::New();
      transform->SetDisplacementField(ReadField<VDimension>(path, option)); // linear interpolation by default
      return transform;
    }
    case TransformInputKind::CompositeMapJSON:
      break;
  }
  auto transform = itk::FoldoverFreeRBFTransform<double, VDimension>::New();
  try
  {
    transform->SetCompositeMap(ReadCompositeMap<VDimension>(path));
  }
  catch (const InputError & error)
  {
    throw InputError(option + " " + error.what());
  }
  return transform;
}

unsigned int
ReferenceGridDimension(const std::string & path, const std::string & option)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, option);
  unsigned int dimension = io->GetNumberOfDimensions();
  while (dimension > 2 && io->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  if (dimension != 2 && dimension != 3)
  {
    Fail(option, path, "a " + std::to_string(dimension) + "-D image; the reference grid must be 2-D or 3-D");
  }
  return dimension;
}

template <unsigned int VDimension>
typename itk::ImageBase<VDimension>::Pointer
ReadReferenceGrid(const std::string & path, const std::string & option)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, option);
  if (ReferenceGridDimension(path, option) != VDimension)
  {
    Fail(option,
         path,
         "a " + std::to_string(ReferenceGridDimension(path, option)) + "-D image, but the transform is " +
           std::to_string(VDimension) + "-D");
  }
  auto grid = itk::ImageBase<VDimension>::New();
  typename itk::ImageBase<VDimension>::SizeType size;
  typename itk::ImageBase<VDimension>::PointType origin;
  typename itk::ImageBase<VDimension>::SpacingType spacing;
  typename itk::ImageBase<VDimension>::DirectionType direction;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    size[d] = io->GetDimensions(d);
    origin[d] = io->GetOrigin(d);
    spacing[d] = io->GetSpacing(d);
    const std::vector<double> axis = io->GetDirection(d);
    for (unsigned int r = 0; r < VDimension; ++r)
    {
      direction(r, d) = r < axis.size() ? axis[r] : (r == d ? 1.0 : 0.0);
    }
    if (!(spacing[d] > 0.0) || !std::isfinite(spacing[d]) || !std::isfinite(origin[d]))
    {
      Fail(option, path, "its spacing or origin along axis " + std::to_string(d) + " is not finite and positive");
    }
  }
  if (std::abs(vnl_determinant(direction.GetVnlMatrix().as_ref())) < 1e-12)
  {
    Fail(option, path, "its direction matrix is not invertible");
  }
  grid->SetRegions(typename itk::ImageBase<VDimension>::RegionType(size));
  grid->SetOrigin(origin);
  grid->SetSpacing(spacing);
  grid->SetDirection(direction);
  return grid;
}

template <unsigned int VDimension>
SampledTransform<VDimension>
SampleTransformInput(const std::string & path,
                     const std::string & option,
                     TransformInputKind kind,
                     const itk::ImageBase<VDimension> * grid)
{
  if (kind == TransformInputKind::CompositeMapJSON)
  {
    // The map's own batched, multi-threaded evaluation: images and det J by the chain rule.
    return SampleCompositeMap<VDimension>(path, option, grid);
  }
  const typename TransformType<VDimension>::Pointer transform = ReadTransformInput<VDimension>(path, option, kind);
  SampledTransform<VDimension> result;
  result.Description =
    kind == TransformInputKind::DisplacementField
      ? DescribeField<VDimension>(
          dynamic_cast<const FieldTransformType<VDimension> *>(transform.GetPointer())->GetDisplacementField())
      : Describe<VDimension>(transform.GetPointer());
  result.Field = FieldImageType<VDimension>::New();
  result.Field->CopyInformation(grid);
  result.Field->SetRegions(grid->GetLargestPossibleRegion());
  result.Field->Allocate();
  typename TransformType<VDimension>::InputPointType probe;
  grid->TransformIndexToPhysicalPoint(grid->GetLargestPossibleRegion().GetIndex(), probe);
  const bool analytic = HasAnalyticJacobian<VDimension>(transform.GetPointer(), probe);
  if (analytic)
  {
    result.AnalyticDeterminant = itk::Image<double, VDimension>::New();
    result.AnalyticDeterminant->CopyInformation(grid);
    result.AnalyticDeterminant->SetRegions(grid->GetLargestPossibleRegion());
    result.AnalyticDeterminant->Allocate();
  }
  std::vector<const TransformType<VDimension> *> parts;
  AppliedParts<VDimension>(transform.GetPointer(), parts);
  auto * field = result.Field->GetBufferPointer();
  double * determinant = analytic ? result.AnalyticDeterminant->GetBufferPointer() : nullptr;
  const auto voxels = static_cast<std::ptrdiff_t>(grid->GetLargestPossibleRegion().GetNumberOfPixels());
  std::atomic<std::ptrdiff_t> firstBad{ voxels };
  tbb::parallel_for(tbb::blocked_range<std::ptrdiff_t>(0, voxels, 4096),
                    [&](const tbb::blocked_range<std::ptrdiff_t> & range)
                    {
                      typename TransformType<VDimension>::InputPointType x;
                      for (std::ptrdiff_t offset = range.begin(); offset < range.end(); ++offset)
                      {
                        grid->TransformIndexToPhysicalPoint(grid->ComputeIndex(offset), x);
                        const auto image = transform->TransformPoint(x);
                        bool finite = true;
                        for (unsigned int d = 0; d < VDimension; ++d)
                        {
                          field[offset][d] = image[d] - x[d];
                          finite = finite && std::isfinite(image[d]);
                        }
                        if (determinant != nullptr)
                        {
                          determinant[offset] = AnalyticJacobian<VDimension>(parts, x).determinant();
                          finite = finite && std::isfinite(determinant[offset]);
                        }
                        if (!finite)
                        {
                          std::ptrdiff_t seen = firstBad.load();
                          while (offset < seen && !firstBad.compare_exchange_weak(seen, offset))
                          {
                          }
                        }
                      }
                    });
  if (firstBad.load() < voxels)
  {
    std::ostringstream index;
    index << grid->ComputeIndex(firstBad.load());
    Fail(option, path, "maps the voxel " + index.str() + " of the reference grid to a non-finite point");
  }
  return result;
}

ITKPointMapping
MapPointsThroughITKInput(const std::string & path,
                         const std::string & option,
                         TransformInputKind kind,
                         const Eigen::MatrixXd & points,
                         const std::string & pointsPath,
                         bool inverse,
                         double tolerance)
{
  if (kind == TransformInputKind::ITKTransformFile)
  {
    // Read once: a composite .h5 may hold large displacement fields.
    const itk::TransformBaseTemplate<double>::Pointer base = ReadITKTransformBase(path, option);
    return base->GetInputSpaceDimension() == 2
             ? MapPoints<2>(
                 AsTransform<2>(base, path, option), path, option, kind, points, pointsPath, inverse, tolerance)
             : MapPoints<3>(
                 AsTransform<3>(base, path, option), path, option, kind, points, pointsPath, inverse, tolerance);
  }
  return TransformInputDimension(path, option, kind) == 2
           ? MapPoints<2>(
               ReadTransformInput<2>(path, option, kind), path, option, kind, points, pointsPath, inverse, tolerance)
           : MapPoints<3>(
               ReadTransformInput<3>(path, option, kind), path, option, kind, points, pointsPath, inverse, tolerance);
}

template itk::Transform<double, 2, 2>::Pointer
ReadTransformInput<2>(const std::string &, const std::string &, TransformInputKind);
template itk::Transform<double, 3, 3>::Pointer
ReadTransformInput<3>(const std::string &, const std::string &, TransformInputKind);
template itk::ImageBase<2>::Pointer
ReadReferenceGrid<2>(const std::string &, const std::string &);
template itk::ImageBase<3>::Pointer
ReadReferenceGrid<3>(const std::string &, const std::string &);
template SampledTransform<2>
SampleTransformInput<2>(const std::string &, const std::string &, TransformInputKind, const itk::ImageBase<2> *);
template SampledTransform<3>
SampleTransformInput<3>(const std::string &, const std::string &, TransformInputKind, const itk::ImageBase<3> *);

} // namespace foldfree
