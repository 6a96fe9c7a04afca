#include "ffAtomicOutputFile.h"
#include "ffInputError.h"
#include "ffTemporaryFiles.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <system_error>

namespace foldfree
{

AtomicOutputFile::AtomicOutputFile(std::string path) : m_Path(std::move(path))
{
  std::random_device device;
  m_TemporaryPath = m_Path + ".tmp-" + std::to_string(device());
  RegisterTemporaryFile(m_TemporaryPath);
  m_Stream.open(m_TemporaryPath, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!m_Stream)
  {
    UnregisterTemporaryFile(m_TemporaryPath);
    throw InputError("cannot write output file '" + m_Path + "': its folder does not exist or is not writable");
  }
}

AtomicOutputFile::~AtomicOutputFile()
{
  if (!m_Committed)
  {
    m_Stream.close();
    std::error_code ignored;
    std::filesystem::remove(m_TemporaryPath, ignored);
    UnregisterTemporaryFile(m_TemporaryPath);
  }
}

void
AtomicOutputFile::Commit()
{
  errno = 0;
  m_Stream.flush();
  m_Stream.close(); // a full disk may show only here
  const bool good = !m_Stream.fail();
  const int writeError = errno;
  std::error_code error;
  if (good)
  {
    std::filesystem::rename(m_TemporaryPath, m_Path, error);
  }
  if (!good || error)
  {
    std::filesystem::remove(m_TemporaryPath, error);
    UnregisterTemporaryFile(m_TemporaryPath);
    throw InputError("cannot write output file '" + m_Path + "': " +
                     (good              ? error.message()
                      : writeError != 0 ? std::strerror(writeError)
                                        : "the write failed"));
  }
  m_Committed = true;
  UnregisterTemporaryFile(m_TemporaryPath);
}

} // namespace foldfree
