#include "ffImageCommandSupport.h"
#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffImageFileIO.h"
#include "ffInputError.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <new>
#include <optional>
#include <vector>

#include <unistd.h>

namespace foldfree
{

int
RunReportingErrors(const std::string & command,
                   std::ostream & err,
                   const std::function<int()> & work,
                   const std::string & sourceLandmarkFile,
                   const std::string & targetLandmarkFile)
{
  const auto clean = [&](const std::string & message)
  { return NameLandmarkFile(WithoutLibraryInternals(message), sourceLandmarkFile, targetLandmarkFile); };
  const OutputLockScope locks;
  try
  {
    return work();
  }
  catch (const InputError & error)
  {
    err << "foldfree " << command << ": " << clean(error.what()) << "\n";
  }
  catch (const itk::ExceptionObject & error)
  {
    err << "foldfree " << command << ": " << clean(ITKErrorMessage(error)) << "\n";
  }
  catch (const std::bad_alloc &)
  {
    err << "foldfree " << command
        << ": out of memory (an input declares more data than this machine holds, or the job is too large)\n";
  }
  catch (const std::exception & error)
  {
    err << "foldfree " << command << ": " << clean(error.what()) << "\n";
  }
  return ExitFailure;
}

void
PrintWrittenFiles(std::ostream & out, const std::vector<std::pair<std::string, std::string>> & files)
{
  std::size_t width = 0;
  for (const auto & [what, path] : files)
  {
    width = std::max(width, what.size());
  }
  out << "wrote:\n";
  for (const auto & [what, path] : files)
  {
    if (!path.empty())
    {
      out << "  " << what << std::string(width + 2 - what.size(), ' ') << path << "\n";
    }
  }
}

void
WriteText(const std::string & path, const std::string & text, const std::string & finalPath)
{
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream << text;
  stream.close();
  if (!stream)
  {
    throw InputError("'" + finalPath + "': cannot write the file");
  }
}

bool
IsTerminal(const std::ostream & stream)
{
  if (&stream == &std::cerr)
  {
    return ::isatty(fileno(stderr));
  }
  if (&stream == &std::cout)
  {
    return ::isatty(fileno(stdout));
  }
  return false;
}

ProgressBar::ProgressBar(std::ostream & stream, std::string label)
  : m_Stream(stream), m_Label(std::move(label)), m_Enabled(IsTerminal(stream))
{
}

ProgressBar::~ProgressBar()
{
  if (m_Drawn)
  {
    Update(1.0);
    m_Stream << "\n" << std::flush;
  }
}

void
ProgressBar::Update(double fraction)
{
  if (!m_Enabled)
  {
    return;
  }
  const int percent = static_cast<int>(100.0 * std::clamp(fraction, 0.0, 1.0));
  if (percent == m_Shown && m_Drawn)
  {
    return;
  }
  m_Shown = percent;
  constexpr int width = 40;
  const int filled = percent * width / 100;
  m_Stream << "\r" << m_Label << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << percent
           << "%" << std::flush;
  m_Drawn = true;
}

void
ProgressBar::Redraw()
{
  if (m_Enabled && m_Shown >= 0)
  {
    const int shown = m_Shown;
    m_Shown = -1;
    Update(shown / 100.0);
  }
}

void
ProgressBar::Clear()
{
  if (m_Drawn)
  {
    m_Stream << "\r" << std::string(m_Label.size() + 50, ' ') << "\r";
    m_Drawn = false;
  }
}

void
ProgressLine(std::ostream & stream, const std::string & line, ProgressBar * bar)
{
  if (bar)
  {
    bar->Clear();
  }
  stream << line << "\n";
  if (bar)
  {
    bar->Redraw();
  }
}

} // namespace foldfree
