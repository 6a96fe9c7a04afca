#pragma once

// Checking bad-input messages: what an InputError says, and whether it names what it must.

#include "ffInputError.h"

#include <string>

namespace foldfree::testing
{

/** The message of the InputError `f` throws, or "" when it throws none (other exceptions propagate). */
template <typename TFunction>
std::string
InputErrorMessage(TFunction && f)
{
  try
  {
    f();
  }
  catch (const InputError & error)
  {
    return error.what();
  }
  return {};
}

/** True if `text` contains `part`. */
inline bool
Contains(const std::string & text, const std::string & part)
{
  return text.find(part) != std::string::npos;
}

} // namespace foldfree::testing
