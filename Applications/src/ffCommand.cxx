#include "ffCommand.h"
#include "ffInputError.h"
#include "ffTemporaryFiles.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <regex>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace foldfree
{

namespace
{
/** Takes the lock file `lock` of the output `finalPath` for this process, or throws InputError naming the run that
 * holds it. A lock whose process is gone (killed before it could remove it) is taken over. A folder where no file
 * can be created gets no lock: writing the output there fails with its own message. */
bool
AcquireOutputLock(const std::string & lock, const std::string & finalPath)
{
  for (int attempt = 0; attempt < 3; ++attempt)
  {
    const int descriptor = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (descriptor >= 0)
    {
      const std::string pid = std::to_string(::getpid()) + "\n";
      const bool written = ::write(descriptor, pid.data(), pid.size()) == ssize_t(pid.size());
      ::close(descriptor);
      if (written)
      {
        RegisterTemporaryFile(lock);
        return true;
      }
      ::unlink(lock.c_str());
      return false;
    }
    if (errno != EEXIST)
    {
      const int code = errno;
      const std::filesystem::path folder = std::filesystem::absolute(finalPath).parent_path();
      if (code == EACCES || code == EROFS || code == ENOENT || code == ENOTDIR)
      {
        // Found now, before any work, rather than by the writer at the end under a temporary name.
        throw InputError("'" + finalPath + "': " +
                         (code == ENOENT || code == ENOTDIR
                            ? "the folder '" + folder.string() + "' does not exist"
                            : "cannot create files in the folder '" + folder.string() + "': " + std::strerror(code)));
      }
      return false;
    }
    long holder = 0;
    std::ifstream(lock) >> holder;
    if (holder == long(::getpid()))
    {
      return false; // this run holds it already (CheckDistinctPaths)
    }
    const bool alive = holder > 0 && (::kill(pid_t(holder), 0) == 0 || errno == EPERM);
    if (alive)
    {
      throw InputError("'" + finalPath + "' is being written by another foldfree run (process " +
                       std::to_string(holder) + ", lock file '" + lock +
                       "'); wait for it to finish, or choose another output");
    }
    if (holder == 0 && attempt == 0)
    {
      ::usleep(100000); // the other run has created the lock and not yet written its process id
      continue;
    }
    ::unlink(lock.c_str()); // its process is gone
  }
  return false;
}

std::string
OutputLockPath(const std::string & finalPath)
{
  const std::filesystem::path path(finalPath);
  return (path.parent_path() / (".foldfree-lock-" + path.filename().string())).string();
}

void
ReleaseOutputLock(const std::string & lock)
{
  ::unlink(lock.c_str());
  UnregisterTemporaryFile(lock);
}

/** The output locks this process holds, taken by CheckDistinctPaths and released by OutputLockScope (or at exit). */
struct HeldOutputLocks
{
  std::mutex Mutex;
  std::vector<std::string> Locks;
  ~HeldOutputLocks()
  {
    for (const std::string & lock : Locks)
    {
      ReleaseOutputLock(lock);
    }
  }
};

HeldOutputLocks &
HeldLocks()
{
  static HeldOutputLocks held;
  return held;
}
} // namespace

OutputLockScope::OutputLockScope()
{
  std::lock_guard<std::mutex> guard(HeldLocks().Mutex);
  m_Held = HeldLocks().Locks.size();
}

OutputLockScope::~OutputLockScope()
{
  std::lock_guard<std::mutex> guard(HeldLocks().Mutex);
  auto & locks = HeldLocks().Locks;
  while (locks.size() > m_Held)
  {
    ReleaseOutputLock(locks.back());
    locks.pop_back();
  }
}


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
  // Two runs writing the same output, even with --force, would both succeed and the last rename would win: each
  // output is locked for the rest of this run, and a second run is refused while the first holds it.
  for (const std::string & output : outputs)
  {
    if (output.empty())
    {
      continue;
    }
    const std::string lock = OutputLockPath(output);
    if (AcquireOutputLock(lock, output))
    {
      std::lock_guard<std::mutex> guard(HeldLocks().Mutex);
      HeldLocks().Locks.push_back(lock);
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

std::string
WithoutLibraryInternals(const std::string & message)
{
  // "ITK ERROR: MetaImageIO(0x55d0c8a0): ", "itk::ERROR: NrrdImageIO(0x...): ", "vtkPoints (0x...): " and
  // "itk::CommonEnums::IOComponent::" say nothing to a user, and an address differs from run to run.
  // A writer's message names the staged file (".foldfree-partial-PID-NAME"); the user knows it as NAME. Library
  // functions and exception classes name themselves ("ExtractLabelSurface: ", OpenVDB's "IoError: ", ITK's
  // "ReadImageInformation: "): a CamelCase word of two humps or more before ": " is such a name.
  static const std::regex prefixes(
    R"((itk::)?(ITK )?ERROR: |[A-Za-z_][A-Za-z0-9_:]* ?\(0x[0-9a-fA-F]+\): ?|\(0x[0-9a-fA-F]+\)|itk::(\w+::)+|\.foldfree-partial-[0-9]+-|\b[A-Z][a-z0-9]+(?:[A-Z][a-z0-9]*)+: )");
  return std::regex_replace(message, prefixes, "");
}

std::string
NameLandmarkFile(const std::string & message, const std::string & sourceFile, const std::string & targetFile)
{
  const std::string & file = message.rfind("source landmarks", 0) == 0   ? sourceFile
                             : message.rfind("target landmarks", 0) == 0 ? targetFile
                                                                         : std::string();
  return file.empty() ? message : "'" + file + "': " + message;
}

LandmarkFitCost
EstimateLandmarkFitCost(std::size_t landmarks, unsigned int dimension)
{
  const double n = double(landmarks) + double(dimension) + 1.0;
  return { 28.0 * n * n, 2.0 / 3.0 * n * n * n };
}

void
CheckLandmarkFitCost(std::size_t landmarks, unsigned int dimension, std::ostream & out, const std::string & command)
{
  const LandmarkFitCost cost = EstimateLandmarkFitCost(landmarks, dimension);
  double available = 0.0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;)
  {
    double kilobytes = 0.0;
    meminfo >> kilobytes;
    if (key == "MemAvailable:")
    {
      available = kilobytes * 1024.0;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  const auto gigabytes = [](double bytes)
  {
    std::ostringstream text;
    text << std::setprecision(bytes < 1e10 ? 2 : 3) << bytes / 1e9 << " GB";
    return text.str();
  };
  if (available > 0.0 && cost.Bytes > available)
  {
    throw InputError(std::to_string(landmarks) + " landmark pairs: each fit solves a dense " +
                     std::to_string(landmarks + dimension + 1) + "-square system that needs about " +
                     gigabytes(cost.Bytes) + ", more than the " + gigabytes(available) +
                     " this machine has available; use fewer landmarks (the cost grows with their square)");
  }
  if (landmarks >= 2000)
  {
    // About 1e10 operations per second on 2 cores (measured: 4000 pairs, 3.7 s per iteration).
    const double seconds = cost.Operations / 1e10;
    out << "foldfree " << command << ": " << landmarks << " landmark pairs: each iteration solves a dense "
        << landmarks + dimension + 1 << "-square system (about " << gigabytes(cost.Bytes) << ", roughly "
        << std::setprecision(2) << std::max(seconds, 1.0) << " s on 2 cores) before its progress line\n";
  }
}

StagedOutputs::~StagedOutputs()
{
  for (const StagedFile & file : m_Files)
  {
    std::error_code ignored;
    if (!m_Committed)
    {
      std::filesystem::remove(file.Temporary, ignored);
      UnregisterTemporaryFile(file.Temporary);
    }
    if (!file.Lock.empty())
    {
      ReleaseOutputLock(file.Lock);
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
  // Two runs writing the same output, even with --force, would both succeed and the last rename would win: the
  // second is refused while the first holds the output's lock.
  const std::string lock = (path.parent_path() / (".foldfree-lock-" + path.filename().string())).string();
  AcquireOutputLock(lock, finalPath);
  std::error_code ignored;
  const bool locked = std::filesystem::exists(lock, ignored);
  m_Files.push_back(
    { temporary, finalPath, locked ? lock : std::string(), std::filesystem::exists(finalPath, ignored) });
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
