#include "ffCommand.h"
#include "ffInputError.h"

#include <filesystem>
#include <sstream>
#include <system_error>

#include <unistd.h>

namespace foldfree
{

void
CheckOutputPath(const std::string & path, bool overwrite, const std::string & option)
{
  if (!overwrite && std::filesystem::exists(path))
  {
    throw InputError("output file '" + path + "' (" + option +
                     ") already exists; pass --force to overwrite it, or choose another path");
  }
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent))
  {
    throw InputError("output file '" + path + "' (" + option + "): folder '" + parent.string() + "' does not exist");
  }
}

RadialKernel
ParseKernelOption(const std::string & text, const std::string & option)
{
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  RadialKernel kernel;
  try
  {
    kernel.Type = ParseKernelType(name);
  }
  catch (const InputError &)
  {
    throw InputError(option + " '" + text +
                     "': unknown kernel; use tps, biharmonic, gaussian:SIGMA or wendland:RADIUS");
  }
  const bool needsParameter = kernel.Type == KernelType::Gaussian || kernel.Type == KernelType::Wendland;
  if (needsParameter != (colon != std::string::npos))
  {
    throw InputError(option + " '" + text + "': " +
                     (needsParameter ? "gaussian and wendland need a width in mm, e.g. gaussian:40 or wendland:80"
                                     : "tps and biharmonic take no parameter"));
  }
  if (needsParameter)
  {
    std::istringstream parameter(text.substr(colon + 1));
    if (!(parameter >> kernel.Parameter) || !parameter.eof())
    {
      throw InputError(option + " '" + text + "': '" + text.substr(colon + 1) + "' is not a number");
    }
  }
  try
  {
    kernel.Validate();
  }
  catch (const InputError & error)
  {
    throw InputError(option + " '" + text + "': " + error.what());
  }
  return kernel;
}

StagedOutputs::~StagedOutputs()
{
  if (!m_Committed)
  {
    for (const auto & file : m_Files)
    {
      std::error_code ignored;
      std::filesystem::remove(file.first, ignored);
    }
  }
}

std::string
StagedOutputs::Stage(const std::string & finalPath)
{
  const std::filesystem::path path(finalPath);
  const std::string temporary =
    (path.parent_path() / (".foldfree-partial-" + std::to_string(::getpid()) + "-" + path.filename().string()))
      .string();
  m_Files.emplace_back(temporary, finalPath);
  return temporary;
}

void
StagedOutputs::Commit()
{
  for (const auto & file : m_Files)
  {
    std::error_code error;
    std::filesystem::rename(file.first, file.second, error);
    if (error)
    {
      throw InputError("cannot move the finished output into place as '" + file.second + "': " + error.message());
    }
  }
  m_Committed = true;
}

} // namespace foldfree
