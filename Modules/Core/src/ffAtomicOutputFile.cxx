#include "ffAtomicOutputFile.h"
#include "ffInputError.h"

#include <cstdio>
#include <filesystem>
#include <random>
#include <system_error>

namespace foldfree
{

AtomicOutputFile::AtomicOutputFile(std::string path) : m_Path(std::move(path))
{
  std::random_device device;
  m_TemporaryPath = m_Path + ".tmp-" + std::to_string(device());
  m_Stream.open(m_TemporaryPath, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!m_Stream)
  {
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
  }
}

void
AtomicOutputFile::Commit()
{
  m_Stream.flush();
  const bool good = static_cast<bool>(m_Stream);
  m_Stream.close();
  std::error_code error;
  if (good)
  {
    std::filesystem::rename(m_TemporaryPath, m_Path, error);
  }
  if (!good || error)
  {
    std::filesystem::remove(m_TemporaryPath, error);
    throw InputError("cannot write output file '" + m_Path + "'" + (good ? ": " + error.message() : ""));
  }
  m_Committed = true;
}

} // namespace foldfree
