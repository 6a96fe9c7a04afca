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

/** Parses a kernel option: `tps`, `biharmonic` (or `r`), `gaussian:SIGMA`, `wendland:RADIUS` (mm). Throws
 * InputError naming `option` and listing the accepted forms. */
RadialKernel
ParseKernelOption(const std::string & text, const std::string & option);

/** \class StagedOutputs
 * \brief All-or-nothing output files: each output is written to a temporary file in its destination folder (same
 * extension, so ITK picks the same image IO), and Commit() renames them all into place once every one was written.
 * Without Commit() (an exception, an early return) the temporary files are removed: no partial outputs.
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
  std::vector<std::pair<std::string, std::string>> m_Files; // (temporary, final)
  bool m_Committed{ false };
};

} // namespace foldfree
