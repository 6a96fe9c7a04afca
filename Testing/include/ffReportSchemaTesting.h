#pragma once

// Every command's report is checked against Documentation/foldfree-report.schema.json by an independent validator
// (Python's jsonschema, Testing/validate-report.py) reading the file as written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace foldfree::testing
{

/** Empty when the report at `path` validates; otherwise what the validator printed. */
inline std::string
ReportSchemaViolations(const std::string & path)
{
  const std::string command =
    "'" FOLDFREE_TEST_PYTHON "' '" FOLDFREE_SOURCE_DIR "/Testing/validate-report.py' '" + path + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE *)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe)
  {
    return "could not start " + command;
  }
  std::string printed;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe.get()))
  {
    printed += buffer.data();
  }
  const int status = pclose(pipe.release());
  if (status != 0 && printed.empty())
  {
    printed = "validator exited with status " + std::to_string(status);
  }
  return status == 0 ? std::string() : printed;
}

} // namespace foldfree::testing

/** Fails the test (non-fatally) with the validator's messages when the report does not validate. */
#define FOLDFREE_EXPECT_REPORT_VALID(path) EXPECT_EQ(::foldfree::testing::ReportSchemaViolations(path), std::string())
