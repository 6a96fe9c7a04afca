#include "ffTextureFiles.h"

#include "ffAtomicOutputFile.h"
#include "ffCSVFields.h"
#include "ffInputError.h"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>

namespace foldfree
{

TextureConstraints
ReadTextureConstraints(const std::string & path)
{
  const auto fail = [&path](std::size_t line, const std::string & what)
  { throw InputError(CSVErrorPrefix("constraints file", path, line) + what); };
  std::string contents;
  const std::string unreadable = ReadTableFile(path, contents);
  if (!unreadable.empty())
  {
    fail(0, unreadable);
  }
  std::istringstream file(contents);
  std::size_t lineNumber = 0;
  std::map<std::string, std::size_t> columns;
  std::vector<int> vertices;
  std::vector<std::pair<double, double>> targets;
  std::vector<std::string> fields;
  while (ReadCSVRecord(file, lineNumber, fields))
  {
    if (columns.empty())
    {
      for (std::size_t c = 0; c < fields.size(); ++c)
      {
        columns[fields[c]] = c;
      }
      for (const char * name : { "vertex", "u", "v" })
      {
        if (!columns.count(name))
        {
          fail(lineNumber, std::string("no column '") + name + "' in the header (expected vertex,u,v)");
        }
      }
      continue;
    }
    const auto field = [&](const char * name) -> std::string
    {
      const std::size_t c = columns[name];
      if (c >= fields.size() || fields[c].empty())
      {
        fail(lineNumber, std::string("field '") + name + "' is missing");
      }
      return fields[c];
    };
    const std::string vertexText = field("vertex");
    char * end = nullptr;
    errno = 0;
    const long vertex = std::strtol(vertexText.c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || vertex < 0 || vertex > 2147483647L)
    {
      fail(lineNumber, "field 'vertex' = '" + vertexText + "' is not a vertex index (an integer >= 0)");
    }
    double uv[2];
    const char * names[2] = { "u", "v" };
    for (int d = 0; d < 2; ++d)
    {
      const std::string text = field(names[d]);
      uv[d] = std::strtod(text.c_str(), &end);
      if (*end != '\0' || !(uv[d] >= 0.0 && uv[d] <= 1.0))
      {
        fail(lineNumber, std::string("field '") + names[d] + "' = '" + text + "' is not a number in [0, 1]");
      }
    }
    vertices.push_back(int(vertex));
    targets.emplace_back(uv[0], uv[1]);
  }
  if (columns.empty())
  {
    fail(0, "no header row (expected vertex,u,v)");
  }
  if (vertices.empty())
  {
    fail(0, "no constraint rows");
  }
  TextureConstraints constraints;
  constraints.Vertices = vertices;
  constraints.Targets.resize(Eigen::Index(targets.size()), 2);
  for (std::size_t k = 0; k < targets.size(); ++k)
  {
    constraints.Targets.row(Eigen::Index(k)) << targets[k].first, targets[k].second;
  }
  return constraints;
}

void
WriteTextureMaterial(const std::string & path, const std::string & textureImage)
{
  AtomicOutputFile material(path);
  material.Stream() << "# foldfree texmap\nnewmtl texture\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nmap_Kd " << textureImage
                    << "\n";
  material.Commit();
}

void
WriteTexturedOBJ(const std::string & path,
                 const PointMatrix<3> & vertices,
                 const PointMatrix<2> & uv,
                 const TriangleMatrix & triangles,
                 const std::string & materialLibrary)
{
  AtomicOutputFile obj(path);
  std::ofstream & out = obj.Stream();
  out << "# foldfree texmap: " << vertices.rows() << " vertices, " << triangles.rows() << " triangles\n";
  if (!materialLibrary.empty())
  {
    out << "mtllib " << materialLibrary << "\nusemtl texture\n";
  }
  out << std::setprecision(17);
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    out << "v " << vertices(v, 0) << " " << vertices(v, 1) << " " << vertices(v, 2) << "\n";
  }
  for (Eigen::Index v = 0; v < uv.rows(); ++v)
  {
    out << "vt " << uv(v, 0) << " " << uv(v, 1) << "\n";
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    out << "f";
    for (int c = 0; c < 3; ++c)
    {
      out << " " << triangles(t, c) + 1 << "/" << triangles(t, c) + 1;
    }
    out << "\n";
  }
  obj.Commit();
}

} // namespace foldfree
