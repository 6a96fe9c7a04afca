#pragma once

#include "ffRadialKernel.h"

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** Exit codes of every subcommand (elastix/ANTs convention). */
enum ExitCode : int
{
  ExitSuccess = 0,
  ExitFailure = 1, ///< runtime failure: unreadable input, invalid data, targets not reached, unwritable output
  ExitUsage = 2    ///< the command line itself is wrong
};

/** Signature of a subcommand (the ANTs tool-as-function pattern): `args` are the arguments after the subcommand
 * name; the command writes only to `out` and `err`, so tests run it in-process. */
using CommandFunction = int (*)(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

/** Fails (throws InputError) if `path` exists and `overwrite` is false, naming the option that allows it.
 * Called for every output before any work starts. */
void
CheckOutputPath(const std::string & path, bool overwrite, const std::string & option);

/** Throws InputError if an output path is one of the inputs (through links and relative paths too), or two outputs
 * are the same file; empty paths are skipped. Called before any work, with or without --force. Then locks every
 * output for the rest of the run (`.foldfree-lock-NAME` beside it, holding the process id), so that a second run
 * writing the same output, --force or not, is refused naming the first; a lock left by a killed run is taken over.
 * The locks are released by the enclosing OutputLockScope, on SIGINT/SIGTERM/SIGHUP, or at exit. */
void
CheckDistinctPaths(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs);

/** \class OutputLockScope
 * \brief Releases, at its end, the output locks CheckDistinctPaths took during its lifetime: one per subcommand run,
 * so that commands run one after another in a process (the tests) do not hold each other's outputs. */
class OutputLockScope
{
public:
  OutputLockScope();
  ~OutputLockScope();
  OutputLockScope(const OutputLockScope &) = delete;
  OutputLockScope &
  operator=(const OutputLockScope &) = delete;

private:
  std::size_t m_Held{ 0 };
};

/** The cost of one landmark fit: every iteration factorises the dense (L + d + 1)-square RBF system (thesis Eq. 2.4),
 * which takes about 28 L^2 bytes in all (measured: 453 MB at L = 4000) and (2/3) L^3 operations. */
struct LandmarkFitCost
{
  double Bytes{ 0.0 };
  double Operations{ 0.0 };
};

LandmarkFitCost
EstimateLandmarkFitCost(std::size_t landmarks, unsigned int dimension);

/** Before the work on `landmarks` pairs: throws InputError with the estimate when one fit needs more memory than the
 * machine has available (/proc/meminfo MemAvailable), and writes the estimate to `out` when a fit is large enough
 * (2000 pairs and more) to take seconds to minutes per iteration before the first line of progress. */
void
CheckLandmarkFitCost(std::size_t landmarks, unsigned int dimension, std::ostream & out, const std::string & command);

/** `message` without the library internals ITK and VTK put in it: "ITK ERROR: Class(0x...): " prefixes, object
 * addresses, "itk::Enum::" scopes, the names of library functions and exception classes, staged file names. */
std::string
WithoutLibraryInternals(const std::string & message);

/** `message` with the file a landmark problem comes from in front: the solver's checks begin "source landmarks: "
 * (the fixed or source points, from `sourceFile`) or "target landmarks: " (`targetFile`) and know no file. Other
 * messages, and empty file names, are left as they are. */
std::string
NameLandmarkFile(const std::string & message, const std::string & sourceFile, const std::string & targetFile);

/** Parses a kernel option: `tps`, `biharmonic` (or `r`), `gaussian:SIGMA`, `wendland:RADIUS` (mm). Throws
 * InputError naming `option` and listing the accepted forms. */
RadialKernel
ParseKernelOption(const std::string & text, const std::string & option);

/** \class StagedOutputs
 * \brief All-or-nothing output files: each output is written to a temporary file in its destination folder (same
 * extension, so ITK picks the same image IO), and Commit() moves them all into place once every one was written.
 * Without Commit() (an exception, an early return, SIGINT/SIGTERM/SIGHUP: ffTemporaryFiles.h) the temporary files
 * are removed: no partial outputs. Commit() replaces the set or nothing: it refuses a file that was not written or
 * an output that appeared since it was staged (another run), and restores the files it replaced when a move fails.
 * An output CheckDistinctPaths has not locked is locked while it is staged.
 */
class StagedOutputs
{
public:
  StagedOutputs() = default;
  ~StagedOutputs();
  StagedOutputs(const StagedOutputs &) = delete;
  StagedOutputs &
  operator=(const StagedOutputs &) = delete;

  /** The temporary path to write `finalPath`'s content to. */
  std::string
  Stage(const std::string & finalPath);

  /** Renames every staged file onto its final path. Throws InputError if one cannot be renamed. */
  void
  Commit();

private:
  struct StagedFile
  {
    std::string Temporary;
    std::string Final;
    /** The lock file taken at Stage() for Final ("" when CheckDistinctPaths holds it, or the folder takes none). */
    std::string Lock;
    /** The final path existed when the file was staged (--force): else one that appears meanwhile is not replaced. */
    bool Existed{ false };
  };
  std::vector<StagedFile> m_Files;
  bool m_Committed{ false };
};

} // namespace foldfree
