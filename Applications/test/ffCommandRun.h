#pragma once

#include "ffCommand.h"

#include <sstream>
#include <string>
#include <vector>

namespace foldfree::testing
{

/** What a subcommand returned and printed, run in-process. */
struct CommandRun
{
  int Code{ -1 };
  std::string Out;
  std::string Err;
};

inline CommandRun
RunCommand(CommandFunction command, const std::vector<std::string> & args)
{
  std::ostringstream out;
  std::ostringstream err;
  CommandRun run;
  run.Code = command(args, out, err);
  run.Out = out.str();
  run.Err = err.str();
  return run;
}

} // namespace foldfree::testing
