#include "ffCommand.h"
#include "ffInputError.h"
#include "ffTemporaryFiles.h"

#include <cerrno>
#include <filesystem>
#include <sstream>
#include <system_error>

#include <unistd.h>

namespace foldfree
{

void
CheckDistinctPaths(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs)
{
  const auto same = [](const std::string & a, const std::string & b)
  { return std::filesystem::weakly_canonical(a) == std::filesystem::weakly_canonical(b); };
  for (std::size_t i = 0; i < outputs.size(); ++i)
  {
    if (outputs[i].empty())
    {
      continue;
    }
    for (const std::string & input : inputs)
    {
      if (!input.empty() && same(input, outputs[i]))
      {
        throw InputError("output '" + outputs[i] + "' is also an input; choose another output path");
      }
    }
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
    {
      if (!outputs[j].empty() && same(outputs[i], outputs[j]))
      {
        throw InputError("'" + outputs[i] + "' is given for two outputs");
      }
    }
  }
}

void
CheckOutputPath(const std::string & path, bool overwrite, const std::string & option)
{
  if (std::filesystem::is_directory(path))
  {
    throw InputError("output file '" + path + "' (" + option + ") is a folder; give a file name");
  }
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
    for (const StagedFile & file : m_Files)
    {
      std::error_code ignored;
      std::filesystem::remove(file.Temporary, ignored);
      UnregisterTemporaryFile(file.Temporary);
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
  std::error_code ignored;
  m_Files.push_back({ temporary, finalPath, std::filesystem::exists(finalPath, ignored) });
  RegisterTemporaryFile(temporary);
  return temporary;
}

void
StagedOutputs::Commit()
{
  namespace fs = std::filesystem;
  // Every file was written (a writer that failed without an exception leaves none, or an empty one) and no output
  // appeared since it was staged (another run writing the same path): checked before anything is replaced.
  for (const StagedFile & file : m_Files)
  {
    std::error_code error;
    const auto size = fs::file_size(file.Temporary, error);
    if (error || size == 0)
    {
      throw InputError("'" + file.Final + "' was not written" + (error ? ": " + error.message() : " (empty file)") +
                       "; no output was replaced");
    }
    if (fs::is_directory(file.Final, error))
    {
      throw InputError("'" + file.Final + "' is a folder; no output was replaced");
    }
    if (!file.Existed && fs::exists(file.Final, error))
    {
      throw InputError("'" + file.Final +
                       "' appeared while this run was working (another run writing the same output?); no output was "
                       "replaced");
    }
  }
  // Replace them as a set: the files already there step aside first, and any failure puts everything back.
  std::vector<std::string> backups(m_Files.size());
  std::vector<char> placed(m_Files.size(), 0);
  const auto rollBack = [&]()
  {
    for (std::size_t k = 0; k < m_Files.size(); ++k)
    {
      std::error_code ignored;
      if (placed[k])
      {
        fs::remove(m_Files[k].Final, ignored);
      }
      if (!backups[k].empty())
      {
        fs::rename(backups[k], m_Files[k].Final, ignored);
      }
    }
  };
  for (std::size_t k = 0; k < m_Files.size(); ++k)
  {
    const StagedFile & file = m_Files[k];
    std::error_code error;
    if (fs::exists(file.Final, error))
    {
      const fs::path path(file.Final);
      const std::string backup =
        (path.parent_path() / (".foldfree-previous-" + std::to_string(::getpid()) + "-" + path.filename().string()))
          .string();
      fs::rename(file.Final, backup, error);
      if (error)
      {
        rollBack();
        throw InputError("cannot replace '" + file.Final + "': " + error.message() + "; no output was replaced");
      }
      backups[k] = backup;
    }
  }
  for (std::size_t k = 0; k < m_Files.size(); ++k)
  {
    const StagedFile & file = m_Files[k];
    // link() refuses an existing target, so a file that appears at the last moment is not replaced either.
    if (::link(file.Temporary.c_str(), file.Final.c_str()) != 0)
    {
      const int code = errno;
      std::error_code error;
      if (code != EEXIST)
      {
        fs::rename(file.Temporary, file.Final, error); // a file system without hard links
      }
      if (code == EEXIST || error)
      {
        rollBack();
        throw InputError("cannot move the finished output into place as '" + file.Final +
                         "': " + (code == EEXIST ? "the file appeared meanwhile (another run?)" : error.message()) +
                         "; no output was replaced");
      }
    }
    placed[k] = 1;
  }
  for (std::size_t k = 0; k < m_Files.size(); ++k)
  {
    std::error_code ignored;
    fs::remove(m_Files[k].Temporary, ignored);
    UnregisterTemporaryFile(m_Files[k].Temporary);
    if (!backups[k].empty())
    {
      fs::remove(backups[k], ignored);
    }
  }
  m_Committed = true;
}

} // namespace foldfree
