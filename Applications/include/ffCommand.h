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
 * are the same file; empty paths are skipped. Called before any work, with or without --force. */
void
CheckDistinctPaths(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs);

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
    /** The final path existed when the file was staged (--force): else one that appears meanwhile is not replaced. */
    bool Existed{ false };
  };
  std::vector<StagedFile> m_Files;
  bool m_Committed{ false };
};

} // namespace foldfree
