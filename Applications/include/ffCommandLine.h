#pragma once

#include "ffCommand.h"

#include <CLI/CLI.hpp>

#include <optional>

namespace foldfree
{

/** Parses a subcommand's arguments. Returns the exit code when the command is done already (--help: 0; a usage
 * error, printed by CLI11: ExitUsage), nothing when it should run. */
inline std::optional<int>
ParseCommandLine(CLI::App & app, const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  try
  {
    // CLI11 takes a vector in reverse order.
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  }
  catch (const CLI::ParseError & error)
  {
    return app.exit(error, out, err) == 0 ? ExitSuccess : ExitUsage;
  }
  return std::nullopt;
}

} // namespace foldfree
