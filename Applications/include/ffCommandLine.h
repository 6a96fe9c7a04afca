#pragma once

#include "ffCommand.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <optional>

namespace foldfree
{

namespace detail
{
/** A CLI11 check that `value` is a number and `accept`s it; else "must be WHAT, not VALUE". */
inline CLI::Validator
NumberCheck(bool (*accept)(double), const std::string & what, const std::string & typeName)
{
  return CLI::Validator(
    [accept, what](std::string & value) -> std::string
    {
      char * end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0')
      {
        return "must be a number, not " + value;
      }
      if (!std::isfinite(number))
      {
        return "must be a finite number, not " + value;
      }
      return accept(number) ? std::string() : "must be " + what + ", not " + value;
    },
    typeName);
}
} // namespace detail

/** Numbers greater than 0: CLI11's PositiveNumber names the largest double (309 digits) in its message. */
inline const CLI::Validator PositiveNumber =
  detail::NumberCheck([](double x) { return x > 0.0; }, "greater than 0", "POSITIVE");

/** Numbers of at least 0: CLI11's NonNegativeNumber names the largest double (309 digits) in its message. */
inline const CLI::Validator NonNegativeNumber =
  detail::NumberCheck([](double x) { return x >= 0.0; }, "0 or more", "NONNEGATIVE");

/** Parses a subcommand's arguments. Returns the exit code when the command is done already (--help: 0; a usage
 * error, printed by CLI11: ExitUsage), nothing when it should run. */
inline std::optional<int>
ParseCommandLine(CLI::App & app, const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  // CLI11 reads "nan" and "inf" as numbers, and its range checks let NaN through (every comparison is false): no
  // option of any command takes a non-finite number.
  const CLI::Validator finite(
    [](std::string & value) -> std::string
    {
      char * end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      return end != value.c_str() && !std::isfinite(number) ? "must be a finite number, not " + value : std::string();
    },
    "");
  for (CLI::Option * option : app.get_options())
  {
    if (option->get_type_name().rfind("FLOAT", 0) == 0)
    {
      option->check(finite);
    }
  }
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
