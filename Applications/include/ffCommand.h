#pragma once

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

} // namespace foldfree
