#pragma once

// What the image subcommands share that needs no ITK header: progress on a terminal, text outputs, errors as one
// line. Image information is Registration's (ffImageInformation.h), its ITK reading and writing ffImageFileIO.h.
#include "ffImageInformation.h"
#include "ffElapsedSeconds.h"
#include "ffLandmarkFileIO.h"

#include <chrono>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace foldfree
{

/** Wall-clock seconds since `start` (the timings of the reports). */
/** Runs a subcommand's work: its InputError, itk::ExceptionObject or other exception becomes one line
 * "foldfree <command>: message" on `err` (WithoutLibraryInternals, and NameLandmarkFile with the landmark files the
 * command read) and ExitFailure. */
int
RunReportingErrors(const std::string & command,
                   std::ostream & err,
                   const std::function<int()> & work,
                   const std::string & sourceLandmarkFile = {},
                   const std::string & targetLandmarkFile = {});

/** Writes `text` to `path` (a staged temporary file); `finalPath` names the file in errors. */
void
WriteText(const std::string & path, const std::string & text, const std::string & finalPath);

/** "wrote:" and a line per (what, path) pair whose path is not empty, the paths aligned. */
void
PrintWrittenFiles(std::ostream & out, const std::vector<std::pair<std::string, std::string>> & files);

/** True if `stream` is std::cerr or std::cout attached to a terminal. */
bool
IsTerminal(const std::ostream & stream);

/** \class ProgressBar
 * \brief `label [#####.....]  45%` redrawn in place on a terminal; silent elsewhere (logs get the per-iteration
 * lines instead). */
class ProgressBar
{
public:
  ProgressBar(std::ostream & stream, std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar &) = delete;
  ProgressBar &
  operator=(const ProgressBar &) = delete;

  /** Redraws the bar at `fraction` in [0, 1] (only when the shown percentage changes). */
  void
  Update(double fraction);

  /** Draws the bar again at its last fraction (after a line of text was printed). */
  void
  Redraw();

  /** Clears the bar so that a line of text can be printed above it; the next Update redraws it. */
  void
  Clear();

  bool
  Enabled() const
  {
    return m_Enabled;
  }

private:
  std::ostream & m_Stream;
  std::string m_Label;
  bool m_Enabled{ false };
  int m_Shown{ -1 };
  bool m_Drawn{ false };
};

/** Prints one line to `stream`, above the active progress bar if there is one. */
void
ProgressLine(std::ostream & stream, const std::string & line, ProgressBar * bar = nullptr);

} // namespace foldfree
