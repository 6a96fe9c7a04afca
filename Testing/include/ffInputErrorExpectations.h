#pragma once

// What the file-format tests of several modules check the same way: a file written from text, and an InputError
// whose message names the file.
#include "ffInputError.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace foldfree::testing
{

/** Writes `text` to `path` byte for byte; returns the path. */
inline std::string
WriteFile(const std::filesystem::path & path, const std::string & text)
{
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/** The InputError message of `action`, after checking that it begins with `path` and holds every `expected`. */
inline std::string
ExpectInputError(const std::function<void()> & action,
                 const std::string & path,
                 const std::vector<std::string> & expected = {})
{
  try
  {
    action();
  }
  catch (const foldfree::InputError & error)
  {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not begin with the path: " << message;
    for (const std::string & part : expected)
    {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
    }
    return message;
  }
  ADD_FAILURE() << "expected InputError for " << path;
  return {};
}

} // namespace foldfree::testing
