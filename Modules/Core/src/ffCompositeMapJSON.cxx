#include "ffCompositeMapJSON.h"
#include "ffAtomicOutputFile.h"
#include "ffInputError.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace foldfree
{

namespace
{

using Json = nlohmann::json;

constexpr const char * Description =
  "x -> x + delta_k * u_k(x), k = 1..K; u_k(x) = sum_j w_kj phi(|x - c_kj|) + A_k x + b_k";

/** `parent` followed by `child`, a member name or an "[i]" index, in the notation of the messages. */
std::string
JoinField(const std::string & parent, const std::string & child)
{
  if (parent.empty() || child.empty())
  {
    return parent + child;
  }
  return child.front() == '[' ? parent + child : parent + "." + child;
}

std::string
IndexField(const std::string & parent, std::size_t index)
{
  return parent + "[" + std::to_string(index) + "]";
}

/** nlohmann's exception text without its "[json.exception.parse_error.101] " prefix. */
std::string
StripExceptionPrefix(const std::string & text)
{
  if (!text.empty() && text.front() == '[')
  {
    const std::size_t end = text.find("] ");
    if (end != std::string::npos)
    {
      return text.substr(end + 2);
    }
  }
  return text;
}

/** "a string", "an array of 2", ... for "got ..." in messages; scalars are shown as they are. */
std::string
Shown(const Json & value)
{
  if (value.is_array())
  {
    return value.empty() ? std::string("an empty array") : "an array of " + std::to_string(value.size());
  }
  if (value.is_object())
  {
    return "an object";
  }
  std::string text = value.dump();
  if (text.size() > 40)
  {
    text = text.substr(0, 37) + "...";
  }
  if (value.is_string())
  {
    return "the string " + text;
  }
  return text;
}

/** A SAX handler that builds the document like nlohmann's DOM parser, and in addition refuses duplicate members
 * and remembers which field it was in when the text stopped being JSON. */
class TrackingParser : public nlohmann::json_sax<Json>
{
public:
  TrackingParser(const std::string & text, Json & root) : m_Text(text), m_Root(root) {}

  bool
  null() override
  {
    Place(Json(nullptr));
    return true;
  }
  bool
  boolean(bool value) override
  {
    Place(Json(value));
    return true;
  }
  bool
  number_integer(number_integer_t value) override
  {
    Place(Json(value));
    return true;
  }
  bool
  number_unsigned(number_unsigned_t value) override
  {
    Place(Json(value));
    return true;
  }
  bool
  number_float(number_float_t value, const string_t & /*text*/) override
  {
    Place(Json(value));
    return true;
  }
  bool
  string(string_t & value) override
  {
    Place(Json(std::move(value)));
    return true;
  }
  bool
  binary(binary_t & value) override
  {
    Place(Json::binary(std::move(value)));
    return true;
  }
  bool
  start_object(std::size_t /*elements*/) override
  {
    m_Frames.push_back(Frame{ Place(Json::object()), {}, false, {} });
    return true;
  }
  bool
  key(string_t & name) override
  {
    Frame & frame = m_Frames.back();
    frame.Key = name;
    frame.HasKey = true;
    if (!frame.Keys.insert(name).second)
    {
      m_ErrorField = CurrentField();
      m_ErrorMessage = "duplicate member";
      return false;
    }
    return true;
  }
  bool
  end_object() override
  {
    m_Frames.pop_back();
    return true;
  }
  bool
  start_array(std::size_t /*elements*/) override
  {
    m_Frames.push_back(Frame{ Place(Json::array()), {}, false, {} });
    return true;
  }
  bool
  end_array() override
  {
    m_Frames.pop_back();
    return true;
  }
  bool
  parse_error(std::size_t position, const std::string & /*lastToken*/, const Json::exception & error) override
  {
    m_ErrorField = CurrentField();
    m_ErrorMessage = "not valid JSON: " + StripExceptionPrefix(error.what());
    if (m_ErrorMessage.find(" line ") == std::string::npos)
    {
      // Only nlohmann's syntax errors carry the position; number overflow (406) does not.
      const std::size_t end = std::min(position, m_Text.size());
      std::size_t line = 1;
      std::size_t lineStart = 0;
      for (std::size_t i = 0; i < end; ++i)
      {
        if (m_Text[i] == '\n')
        {
          ++line;
          lineStart = i + 1;
        }
      }
      m_ErrorMessage += " at line " + std::to_string(line) + ", column " + std::to_string(end - lineStart);
    }
    return false;
  }

  /** The field and the reason when parsing stopped. */
  const std::string &
  ErrorField() const
  {
    return m_ErrorField;
  }
  const std::string &
  ErrorMessage() const
  {
    return m_ErrorMessage;
  }

private:
  struct Frame
  {
    Json * Value;
    std::string Key;
    bool HasKey;
    std::set<std::string> Keys;
  };

  // Stores `value` where the parser is: the root, the end of the open array, or the open object's current key.
  // Pointers to open containers stay valid: a container is only appended to while it is the innermost one.
  Json *
  Place(Json && value)
  {
    if (m_Frames.empty())
    {
      m_Root = std::move(value);
      return &m_Root;
    }
    Json & container = *m_Frames.back().Value;
    if (container.is_array())
    {
      container.push_back(std::move(value));
      return &container.back();
    }
    Json & slot = container[m_Frames.back().Key];
    slot = std::move(value);
    return &slot;
  }

  // The innermost open containers' current elements; in the innermost array, the element being read.
  std::string
  CurrentField() const
  {
    std::string field;
    for (std::size_t level = 0; level < m_Frames.size(); ++level)
    {
      const Frame & frame = m_Frames[level];
      if (frame.Value->is_array())
      {
        const std::size_t size = frame.Value->size();
        const bool innermost = level + 1 == m_Frames.size();
        if (innermost || size > 0)
        {
          field = IndexField(field, innermost ? size : size - 1);
        }
      }
      else if (frame.HasKey)
      {
        field = JoinField(field, frame.Key);
      }
    }
    return field;
  }

  const std::string & m_Text;
  Json & m_Root;
  std::vector<Frame> m_Frames{};
  std::string m_ErrorField{};
  std::string m_ErrorMessage{};
};

/** Parses `text`; on failure throws InputError "<path>: <field>: <reason>", the field inside `text` placed under
 * `baseField`. */
Json
ParseText(const std::string & text, const std::string & path, const std::string & baseField)
{
  Json root;
  TrackingParser parser(text, root);
  if (!Json::sax_parse(text, &parser))
  {
    const std::string field = JoinField(baseField, parser.ErrorField());
    throw InputError(path + ": " + (field.empty() ? "" : field + ": ") + parser.ErrorMessage());
  }
  return root;
}

/** Validation of a parsed transform file; every failure names the path and the field. */
class FileReader
{
public:
  explicit FileReader(std::string path) : m_Path(std::move(path)) {}

  [[noreturn]] void
  Fail(const std::string & field, const std::string & what) const
  {
    throw InputError(m_Path + ": " + (field.empty() ? "" : field + ": ") + what);
  }

  const Json &
  Member(const Json & object, const std::string & field, const char * name) const
  {
    const auto found = object.find(name);
    if (found == object.end())
    {
      Fail(JoinField(field, name), "required member is missing");
    }
    return *found;
  }

  const Json *
  OptionalMember(const Json & object, const char * name) const
  {
    const auto found = object.find(name);
    return found == object.end() ? nullptr : &*found;
  }

  void
  ExpectObject(const Json & value, const std::string & field) const
  {
    if (!value.is_object())
    {
      Fail(field, "expected an object, got " + Shown(value));
    }
  }

  void
  OnlyMembers(const Json & object,
              const std::string & field,
              std::initializer_list<const char *> allowed,
              const std::string & owner) const
  {
    for (const auto & item : object.items())
    {
      bool known = false;
      std::string list;
      for (const char * name : allowed)
      {
        known = known || item.key() == name;
        list += (list.empty() ? "" : ", ") + std::string(name);
      }
      if (!known)
      {
        Fail(JoinField(field, item.key()),
             "unknown member of " + owner + " (formatVersion " + std::to_string(CompositeMapFileFormatVersion) +
               " allows " + list + ")");
      }
    }
  }

  const std::string &
  String(const Json & value, const std::string & field) const
  {
    if (!value.is_string())
    {
      Fail(field, "expected a string, got " + Shown(value));
    }
    return value.get_ref<const std::string &>();
  }

  void
  ExpectString(const Json & value, const std::string & field, const std::string & expected, const char * why) const
  {
    if (String(value, field) != expected)
    {
      Fail(field, "expected \"" + expected + "\"" + why + ", got " + Shown(value));
    }
  }

  double
  Number(const Json & value, const std::string & field) const
  {
    if (!value.is_number())
    {
      Fail(field, "expected a number, got " + Shown(value));
    }
    const double number = value.get<double>();
    if (!std::isfinite(number))
    {
      Fail(field, "expected a finite number, got " + value.dump());
    }
    return number;
  }

  /** `value` must be an array of `rows` (any count if negative) rows of VDimension numbers. */
  template <unsigned int VDimension>
  PointMatrix<VDimension>
  Rows(const Json & value, const std::string & field, long rows = -1) const
  {
    const std::string shape = std::to_string(VDimension) + " numbers";
    if (!value.is_array() || (rows >= 0 && value.size() != static_cast<std::size_t>(rows)))
    {
      Fail(field,
           "expected " + (rows >= 0 ? std::to_string(rows) : std::string("an array of")) + " rows of " + shape +
             ", got " + Shown(value));
    }
    PointMatrix<VDimension> matrix(static_cast<Eigen::Index>(value.size()), static_cast<Eigen::Index>(VDimension));
    for (std::size_t row = 0; row < value.size(); ++row)
    {
      const VectorType<VDimension> vector = Vector<VDimension>(value[row], IndexField(field, row));
      matrix.row(static_cast<Eigen::Index>(row)) = vector.transpose();
    }
    return matrix;
  }

  template <unsigned int VDimension>
  VectorType<VDimension>
  Vector(const Json & value, const std::string & field) const
  {
    if (!value.is_array() || value.size() != VDimension)
    {
      Fail(field, "expected " + std::to_string(VDimension) + " numbers, got " + Shown(value));
    }
    VectorType<VDimension> vector;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      vector[d] = Number(value[d], IndexField(field, d));
    }
    return vector;
  }

private:
  std::string m_Path;
};

Json
LoadDocument(const std::string & path)
{
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
  {
    throw InputError(path + ": is a folder, not a transform file");
  }
  std::ifstream file(path, std::ios::in | std::ios::binary);
  if (!file)
  {
    throw InputError(path + ": cannot open the transform file (" +
                     (std::filesystem::exists(path, error) ? "not readable" : "no such file") + ")");
  }
  const std::string text{ std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>() };
  if (file.bad())
  {
    throw InputError(path + ": cannot read the transform file");
  }
  return ParseText(text, path, "");
}

/** Checks every member but "steps"'s elements and returns what the file says about itself. */
CompositeMapFileInfo
ReadHeader(const Json & root, const FileReader & reader)
{
  if (!root.is_object())
  {
    reader.Fail("", "expected a JSON object at the top level, got " + Shown(root));
  }
  reader.ExpectString(
    reader.Member(root, "", "format"), "format", CompositeMapFileFormat, " (a FoldFree transform file)");

  // The version before anything else: a newer version may change every other member.
  const Json & version = reader.Member(root, "", "formatVersion");
  if (!version.is_number_integer())
  {
    reader.Fail("formatVersion", "expected an integer, got " + Shown(version));
  }
  const bool newer = version.is_number_unsigned() && version.get<std::uint64_t>() > CompositeMapFileFormatVersion;
  if (newer || version.get<std::int64_t>() != static_cast<std::int64_t>(CompositeMapFileFormatVersion))
  {
    reader.Fail("formatVersion",
                "unsupported version " + version.dump() + (newer ? " (newer than this build)" : "") +
                  ": this build reads formatVersion " + std::to_string(CompositeMapFileFormatVersion));
  }

  reader.OnlyMembers(root,
                     "",
                     { "format",
                       "formatVersion",
                       "dimension",
                       "coordinateSystem",
                       "units",
                       "description",
                       "writer",
                       "metadata",
                       "steps" },
                     "the transform file");

  CompositeMapFileInfo info;
  const Json & dimension = reader.Member(root, "", "dimension");
  if (!dimension.is_number_unsigned() || (dimension.get<std::uint64_t>() != 2 && dimension.get<std::uint64_t>() != 3))
  {
    reader.Fail("dimension", "expected 2 or 3, got " + Shown(dimension));
  }
  info.Dimension = dimension.get<unsigned int>();

  reader.ExpectString(
    reader.Member(root, "", "coordinateSystem"), "coordinateSystem", "LPS", " (ITK physical coordinates)");
  reader.ExpectString(reader.Member(root, "", "units"), "units", "mm", "");
  if (const Json * description = reader.OptionalMember(root, "description"))
  {
    reader.String(*description, "description");
  }
  if (const Json * writer = reader.OptionalMember(root, "writer"))
  {
    reader.ExpectObject(*writer, "writer");
    reader.OnlyMembers(*writer, "writer", { "name", "version" }, "the writer object");
    if (const Json * name = reader.OptionalMember(*writer, "name"))
    {
      reader.String(*name, "writer.name");
    }
    if (const Json * writerVersion = reader.OptionalMember(*writer, "version"))
    {
      info.WriterVersion = reader.String(*writerVersion, "writer.version");
    }
  }
  if (const Json * metadata = reader.OptionalMember(root, "metadata"))
  {
    reader.ExpectObject(*metadata, "metadata");
    info.MetadataJSON = metadata->dump();
  }
  const Json & steps = reader.Member(root, "", "steps");
  if (!steps.is_array())
  {
    reader.Fail("steps", "expected an array of steps, got " + Shown(steps));
  }
  return info;
}

RadialKernel
ReadKernel(const Json & value, const std::string & field, const FileReader & reader)
{
  reader.ExpectObject(value, field);
  const std::string typeField = JoinField(field, "type");
  const std::string & name = reader.String(reader.Member(value, field, "type"), typeField);
  RadialKernel kernel;
  try
  {
    kernel.Type = ParseKernelType(name);
  }
  catch (const InputError & error)
  {
    reader.Fail(typeField, error.what());
  }
  const std::string canonical(KernelTypeName(kernel.Type));
  if (name != canonical)
  {
    reader.Fail(typeField, "'" + name + "' is spelled \"" + canonical + "\" in transform files");
  }
  const char * parameter = kernel.Type == KernelType::Gaussian   ? "sigma"
                           : kernel.Type == KernelType::Wendland ? "support"
                                                                 : nullptr;
  const std::string owner = "a " + canonical + " kernel";
  if (parameter == nullptr)
  {
    reader.OnlyMembers(value, field, { "type" }, owner);
    return kernel;
  }
  reader.OnlyMembers(value, field, { "type", parameter }, owner);
  const std::string parameterField = JoinField(field, parameter);
  kernel.Parameter = reader.Number(reader.Member(value, field, parameter), parameterField);
  try
  {
    kernel.Validate();
  }
  catch (const InputError & error)
  {
    reader.Fail(parameterField, error.what());
  }
  return kernel;
}

template <unsigned int VDimension>
CompositeMap<VDimension>
ReadSteps(const Json & steps, const FileReader & reader)
{
  CompositeMap<VDimension> map;
  for (std::size_t k = 0; k < steps.size(); ++k)
  {
    const Json & step = steps[k];
    const std::string field = IndexField("steps", k);
    reader.ExpectObject(step, field);
    reader.OnlyMembers(
      step, field, { "stepLength", "kernel", "centres", "weights", "affineMatrix", "translation" }, "a step");

    const std::string stepLengthField = JoinField(field, "stepLength");
    const Json & stepLengthValue = reader.Member(step, field, "stepLength");
    const double stepLength = reader.Number(stepLengthValue, stepLengthField);
    if (!(stepLength > 0.0 && stepLength <= 1.0))
    {
      reader.Fail(stepLengthField, "expected a number in (0, 1], got " + stepLengthValue.dump());
    }
    const RadialKernel kernel = ReadKernel(reader.Member(step, field, "kernel"), JoinField(field, "kernel"), reader);
    const PointMatrix<VDimension> centres =
      reader.Rows<VDimension>(reader.Member(step, field, "centres"), JoinField(field, "centres"));
    const std::string weightsField = JoinField(field, "weights");
    const Json & weightsValue = reader.Member(step, field, "weights");
    if (weightsValue.is_array() && weightsValue.size() != static_cast<std::size_t>(centres.rows()))
    {
      reader.Fail(weightsField,
                  std::to_string(weightsValue.size()) + " rows for " + std::to_string(centres.rows()) +
                    " centres: expected one weight vector per centre");
    }
    const PointMatrix<VDimension> weights = reader.Rows<VDimension>(weightsValue, weightsField, centres.rows());
    const PointMatrix<VDimension> affineRows = reader.Rows<VDimension>(
      reader.Member(step, field, "affineMatrix"), JoinField(field, "affineMatrix"), static_cast<long>(VDimension));
    const VectorType<VDimension> translation =
      reader.Vector<VDimension>(reader.Member(step, field, "translation"), JoinField(field, "translation"));

    RBFInterpolant<VDimension> interpolant;
    try
    {
      interpolant.SetCoefficients(kernel, centres, weights, SquareMatrixType<VDimension>(affineRows), translation);
    }
    catch (const InputError & error)
    {
      reader.Fail(field, error.what());
    }
    map.AppendStep(std::move(interpolant), stepLength);
  }
  return map;
}

std::string
NumberText(double value)
{
  // nlohmann prints the shortest text that reads back to the same double (Grisu2 with a round-trip guarantee).
  return Json(value).dump();
}

void
WriteRow(std::ostream & out, const double * values, unsigned int count)
{
  out << '[';
  for (unsigned int d = 0; d < count; ++d)
  {
    out << (d == 0 ? "" : ", ") << NumberText(values[d]);
  }
  out << ']';
}

/** Writes `rows` as an array member, one row a line; `indent` is the member's indentation. */
template <unsigned int VDimension, typename TMatrix>
void
WriteRows(std::ostream & out, const char * name, const TMatrix & rows, const std::string & indent)
{
  out << indent << '"' << name << "\": [";
  for (Eigen::Index row = 0; row < rows.rows(); ++row)
  {
    double values[VDimension];
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      values[d] = rows(row, d);
    }
    out << (row == 0 ? "\n" : ",\n") << indent << "  ";
    WriteRow(out, values, VDimension);
  }
  out << (rows.rows() > 0 ? "\n" + indent : std::string()) << "],\n";
}

/** The first non-finite row of `rows`, or -1. */
template <typename TMatrix>
Eigen::Index
FirstNonFiniteRow(const TMatrix & rows)
{
  for (Eigen::Index row = 0; row < rows.rows(); ++row)
  {
    if (!rows.row(row).allFinite())
    {
      return row;
    }
  }
  return -1;
}

/** Refuses a map the reader would refuse, before any file is opened. */
template <unsigned int VDimension>
void
CheckWritable(const std::string & path, const CompositeMap<VDimension> & map)
{
  const auto fail = [&](const std::string & field, const std::string & what)
  { throw InputError(path + ": " + field + ": " + what + "; the transform file would not be readable"); };
  for (std::size_t k = 0; k < map.GetNumberOfSteps(); ++k)
  {
    const auto & step = map.GetStep(k);
    const std::string field = IndexField("steps", k);
    if (!(step.StepLength > 0.0 && step.StepLength <= 1.0))
    {
      std::ostringstream value;
      value.precision(17);
      value << step.StepLength;
      fail(JoinField(field, "stepLength"), value.str() + " is not in (0, 1]");
    }
    const RBFInterpolant<VDimension> & interpolant = step.Interpolant;
    try
    {
      interpolant.GetKernel().Validate();
    }
    catch (const InputError & error)
    {
      fail(JoinField(field, "kernel"), error.what());
    }
    const std::pair<const char *, Eigen::Index> nonFinite[] = {
      { "centres", FirstNonFiniteRow(interpolant.GetCentres()) },
      { "weights", FirstNonFiniteRow(interpolant.GetWeights()) },
      { "affineMatrix", FirstNonFiniteRow(interpolant.GetAffineMatrix()) },
    };
    for (const auto & [name, row] : nonFinite)
    {
      if (row >= 0)
      {
        fail(IndexField(JoinField(field, name), static_cast<std::size_t>(row)), "not a finite number");
      }
    }
    if (!interpolant.GetTranslation().allFinite())
    {
      fail(JoinField(field, "translation"), "not a finite number");
    }
    if (interpolant.GetWeights().rows() != interpolant.GetCentres().rows())
    {
      fail(JoinField(field, "weights"), "not one weight vector per centre");
    }
  }
}

} // namespace

template <unsigned int VDimension>
void
WriteCompositeMap(const std::string & path,
                  const CompositeMap<VDimension> & map,
                  const std::string & writerVersion,
                  const std::string & metadataJSON)
{
  const Json metadata = ParseText(metadataJSON, path, "metadata");
  if (!metadata.is_object())
  {
    throw InputError(path + ": metadata: expected the text of a JSON object, got " + Shown(metadata));
  }
  CheckWritable(path, map);
  std::string versionText;
  try
  {
    versionText = Json(writerVersion).dump();
  }
  catch (const Json::exception & error)
  {
    throw InputError(path + ": writer.version: " + StripExceptionPrefix(error.what()));
  }
  std::string metadataText = metadata.dump(2);
  for (std::size_t at = metadataText.find('\n'); at != std::string::npos; at = metadataText.find('\n', at + 3))
  {
    metadataText.replace(at, 1, "\n  "); // strings hold no raw newlines, so only the layout is indented
  }

  std::ostringstream out;
  out << "{\n"
      << "  \"format\": " << Json(CompositeMapFileFormat).dump() << ",\n"
      << "  \"formatVersion\": " << CompositeMapFileFormatVersion << ",\n"
      << "  \"dimension\": " << VDimension << ",\n"
      << "  \"coordinateSystem\": \"LPS\",\n"
      << "  \"units\": \"mm\",\n"
      << "  \"description\": " << Json(Description).dump() << ",\n"
      << "  \"writer\": { \"name\": \"foldfree\", \"version\": " << versionText << " },\n"
      << "  \"metadata\": " << metadataText << ",\n"
      << "  \"steps\": [";
  for (std::size_t k = 0; k < map.GetNumberOfSteps(); ++k)
  {
    const auto & step = map.GetStep(k);
    const RBFInterpolant<VDimension> & interpolant = step.Interpolant;
    const RadialKernel & kernel = interpolant.GetKernel();
    out << (k == 0 ? "\n" : ",\n") << "    {\n"
        << "      \"stepLength\": " << NumberText(step.StepLength) << ",\n"
        << "      \"kernel\": { \"type\": " << Json(std::string(KernelTypeName(kernel.Type))).dump();
    if (kernel.Type == KernelType::Gaussian)
    {
      out << ", \"sigma\": " << NumberText(kernel.Parameter);
    }
    else if (kernel.Type == KernelType::Wendland)
    {
      out << ", \"support\": " << NumberText(kernel.Parameter);
    }
    out << " },\n";
    WriteRows<VDimension>(out, "centres", interpolant.GetCentres(), "      ");
    WriteRows<VDimension>(out, "weights", interpolant.GetWeights(), "      ");
    WriteRows<VDimension>(out, "affineMatrix", interpolant.GetAffineMatrix(), "      ");
    out << "      \"translation\": ";
    WriteRow(out, interpolant.GetTranslation().data(), VDimension);
    out << "\n    }";
  }
  out << (map.GetNumberOfSteps() > 0 ? "\n  " : "") << "]\n}\n";

  AtomicOutputFile file(path);
  file.Stream() << out.str();
  file.Commit();
}

template <unsigned int VDimension>
CompositeMap<VDimension>
ReadCompositeMap(const std::string & path, CompositeMapFileInfo * info)
{
  const Json root = LoadDocument(path);
  const FileReader reader(path);
  const CompositeMapFileInfo header = ReadHeader(root, reader);
  if (header.Dimension != VDimension)
  {
    reader.Fail("dimension",
                "the file holds a " + std::to_string(header.Dimension) + "-D map, expected a " +
                  std::to_string(VDimension) + "-D one");
  }
  CompositeMap<VDimension> map = ReadSteps<VDimension>(root.at("steps"), reader);
  if (info != nullptr)
  {
    *info = header;
  }
  return map;
}

CompositeMapFileInfo
ReadCompositeMapInfo(const std::string & path)
{
  const Json root = LoadDocument(path);
  const FileReader reader(path);
  const CompositeMapFileInfo header = ReadHeader(root, reader);
  if (header.Dimension == 2)
  {
    ReadSteps<2>(root.at("steps"), reader);
  }
  else
  {
    ReadSteps<3>(root.at("steps"), reader);
  }
  return header;
}

template void
WriteCompositeMap<2>(const std::string &, const CompositeMap<2> &, const std::string &, const std::string &);
template void
WriteCompositeMap<3>(const std::string &, const CompositeMap<3> &, const std::string &, const std::string &);
template CompositeMap<2>
ReadCompositeMap<2>(const std::string &, CompositeMapFileInfo *);
template CompositeMap<3>
ReadCompositeMap<3>(const std::string &, CompositeMapFileInfo *);

std::string
CertificateSummaryJSON(const CertificateSummary & certificate)
{
  // JSON has no infinity: an unbounded value is written as null.
  const auto number = [](double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); };
  const auto vector = [](const Eigen::VectorXd & v)
  {
    Json values = Json::array();
    for (Eigen::Index k = 0; k < v.size(); ++k)
    {
      values.push_back(v(k));
    }
    return values;
  };
  Json json;
  json["enabled"] = certificate.Enabled;
  json["domainLower"] = vector(certificate.DomainLower);
  json["domainUpper"] = vector(certificate.DomainUpper);
  json["certifies"] = "det J > 0 at every point of the box; singular values of J within the range below";
  json["maximumDistortion"] = number(certificate.MaximumDistortion);
  json["singularValueLower"] = number(certificate.SingularValueLower);
  json["singularValueUpper"] = number(certificate.SingularValueUpper);
  json["coneCells"] = certificate.ConeCells;
  json["coneSingularValueLower"] = number(certificate.ConeCells > 0 ? certificate.ConeSingularValueLower : 0.0);
  json["coneSingularValueUpper"] = number(certificate.ConeSingularValueUpper);
  json["stencilSpacing"] = certificate.StencilSpacing;
  json["stencilCertifiedFraction"] = certificate.StencilCertifiedFraction;
  json["cells"] = certificate.Cells;
  json["refinements"] = certificate.Refinements;
  json["depth"] = certificate.Depth;
  return json.dump();
}

} // namespace foldfree
