#pragma once

// libFuzzer targets read files, as the parsers do: each input is written to a file of the target's own (per-process)
// name with the extension that selects the format, and the reader runs on it. An InputError is the expected answer to
// a bad file; anything else (another exception, a crash, a sanitizer report, a hang) is a finding.
#include "ffInputError.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include <unistd.h>

namespace foldfree::fuzzing
{

/** Writes `size` bytes to a file named after this process with `extension`, and returns its path. */
inline std::string
WriteInput(const std::uint8_t * data, std::size_t size, const std::string & extension)
{
  static const std::string folder = std::filesystem::temp_directory_path().string(); // $TMPDIR or /tmp
  const std::string path = folder + "/foldfree-fuzz-" + std::to_string(::getpid()) + extension;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char *>(data), std::streamsize(size));
  return path;
}

/** Writes all bytes but the first to a file whose extension the first byte picks from `extensions` (so one target
 * fuzzes every format a reader chooses by name), and returns its path; "" for an empty input. */
inline std::string
WriteInputNamedByFirstByte(const std::uint8_t * data, std::size_t size, std::initializer_list<const char *> extensions)
{
  if (size == 0)
  {
    return {};
  }
  return WriteInput(data + 1, size - 1, *(extensions.begin() + data[0] % extensions.size()));
}

/** Runs `read` and accepts an InputError as its answer. */
template <typename TRead>
void
ExpectAnswer(TRead && read)
{
  try
  {
    read();
  }
  catch (const InputError &)
  {
  }
}

} // namespace foldfree::fuzzing
