#pragma once

#include <vtkAlgorithm.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkLogger.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <cctype>
#include <string>
#include <vector>

namespace foldfree::detail
{

/** \class VTKMessages
 * \brief Collects the errors and warnings of the VTK objects it watches. VTK prints a message (to the output window
 * and through vtkLogger to stderr) only when its object has no observer for it, so watching an algorithm, its executive
 * and (for XML readers) its parser keeps the terminal quiet, and the text goes into the InputError instead. Readers
 * in VTK 9.1 leave GetErrorCode() at 0 on most failures, so these messages are also how a failure is noticed.
 * Observers are per object: unlike swapping the global vtkOutputWindow or switching GlobalWarningDisplay off, this
 * does not touch what other threads or other code see.
 */
class VTKMessages : public vtkCommand
{
public:
  static VTKMessages *
  New()
  {
    return new VTKMessages;
  }

  /** Watches `algorithm` and its executive, which reports the algorithm's failures under its own name. */
  void
  Watch(vtkAlgorithm * algorithm)
  {
    for (vtkObject * object :
         { static_cast<vtkObject *>(algorithm), static_cast<vtkObject *>(algorithm->GetExecutive()) })
    {
      object->AddObserver(vtkCommand::ErrorEvent, this);
      object->AddObserver(vtkCommand::WarningEvent, this);
    }
  }

  void
  Execute(vtkObject *, unsigned long event, void * callData) override
  {
    const std::string text = Clean(callData ? static_cast<const char *>(callData) : "");
    // The executive only repeats that the algorithm failed, with a dump of the request.
    const bool fromExecutive = text.rfind("Algorithm ", 0) == 0 && text.find("returned failure") != std::string::npos;
    if (event == vtkCommand::ErrorEvent)
    {
      m_Failed = true;
    }
    if (!fromExecutive && !text.empty())
    {
      m_Messages.push_back(text);
    }
  }

  bool
  Failed() const
  {
    return m_Failed;
  }

  /** Whether no message was collected (an executive's bare "returned failure" is not one). */
  bool
  Empty() const
  {
    return m_Messages.empty();
  }

  std::string
  Summary() const
  {
    std::string summary;
    for (const std::string & message : m_Messages)
    {
      summary += (summary.empty() ? "" : "; ") + message;
    }
    return summary.empty() ? std::string("VTK reported a failure") : summary;
  }

  /** "ERROR: In <VTK source file>, line N\n<Class> (0x...): <message>\n\n" -> "<message>", first line only. */
  static std::string
  Clean(std::string text)
  {
    if (text.rfind("ERROR: In ", 0) == 0 || text.rfind("Warning: In ", 0) == 0)
    {
      const std::size_t newline = text.find('\n');
      text = newline == std::string::npos ? std::string() : text.substr(newline + 1);
    }
    const std::size_t objectEnd = text.find("): ");
    if (objectEnd != std::string::npos && objectEnd < text.find('\n'))
    {
      text = text.substr(objectEnd + 3);
    }
    const std::size_t newline = text.find('\n');
    if (newline != std::string::npos)
    {
      text.erase(newline);
    }
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    {
      text.pop_back();
    }
    return text;
  }

private:
  std::vector<std::string> m_Messages;
  bool m_Failed{ false };
};

/** \class VTKOutputCapture
 * \brief For its lifetime, the errors VTK sends to its global output window, from the objects a reader makes inside
 * itself (vtkXMLDataElement, vtkPoints: no observer can be attached to them), are collected instead of printed with
 * the objects' addresses, and VTK's logger prints nothing to stderr. A reader that produced any of them has failed,
 * whatever it returned. It swaps process-wide state (the output window instance, the logger's stderr verbosity), so
 * it is meant for the single-threaded file reading of the command line; the previous state comes back at its end.
 */
class VTKOutputCapture
{
public:
  VTKOutputCapture()
    : m_Previous(vtkOutputWindow::GetInstance()),
      m_Verbosity(vtkLogger::GetCurrentVerbosityCutoff()),
      m_Collector(vtkSmartPointer<Collector>::New())
  {
    vtkOutputWindow::SetInstance(m_Collector);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~VTKOutputCapture()
  {
    vtkOutputWindow::SetInstance(m_Previous);
    vtkLogger::SetStderrVerbosity(m_Verbosity);
  }
  VTKOutputCapture(const VTKOutputCapture &) = delete;
  VTKOutputCapture &
  operator=(const VTKOutputCapture &) = delete;

  /** The errors collected so far, cleaned as VTKMessages cleans them. */
  const std::vector<std::string> &
  Errors() const
  {
    return m_Collector->Errors;
  }

private:
  class Collector : public vtkOutputWindow
  {
  public:
    static Collector *
    New()
    {
      auto * collector = new Collector;
      collector->InitializeObjectBase();
      return collector;
    }
    void
    DisplayErrorText(const char * text) override
    {
      const std::string cleaned = VTKMessages::Clean(text ? text : "");
      Errors.push_back(cleaned.empty() ? std::string("VTK reported an error") : cleaned);
    }
    void
    DisplayText(const char *) override
    {
    }
    void
    DisplayWarningText(const char *) override
    {
    }
    void
    DisplayGenericWarningText(const char *) override
    {
    }
    void
    DisplayDebugText(const char *) override
    {
    }
    std::vector<std::string> Errors;
  };

  vtkSmartPointer<vtkOutputWindow> m_Previous;
  vtkLogger::Verbosity m_Verbosity;
  vtkSmartPointer<Collector> m_Collector;
};

} // namespace foldfree::detail
