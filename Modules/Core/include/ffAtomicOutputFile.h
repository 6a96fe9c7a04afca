#pragma once

#include <fstream>
#include <string>

namespace foldfree
{

/** \class AtomicOutputFile
 * \brief Writes to a temporary file beside `path` and renames it onto `path` on Commit(), so that a failure
 * (exception, early return) never leaves a partial output. Without Commit() the temporary file is removed.
 * \ingroup FoldFreeCore
 */
class AtomicOutputFile
{
public:
  /** Throws InputError naming `path` if its folder cannot be written. */
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile &) = delete;
  AtomicOutputFile &
  operator=(const AtomicOutputFile &) = delete;

  std::ofstream &
  Stream()
  {
    return m_Stream;
  }

  /** Flushes, checks the stream, and renames the temporary file onto the path. Throws InputError on failure. */
  void
  Commit();

private:
  std::string m_Path;
  std::string m_TemporaryPath;
  std::ofstream m_Stream;
  bool m_Committed{ false };
};

} // namespace foldfree
