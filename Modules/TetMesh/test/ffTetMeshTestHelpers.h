#pragma once

// Helpers shared by the TetMesh tests: the real CGAL meshes (Debian libcgal-demo) and InputError messages.

#include "ffInputError.h"
#include "ffTestingHelpers.h"

#include <cstdlib>
#include <filesystem>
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
