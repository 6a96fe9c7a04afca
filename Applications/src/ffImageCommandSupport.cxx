#include "ffImageCommandSupport.h"
#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffImageIO.h"
#include "ffInputError.h"

#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

namespace foldfree
{

itk::ImageIOBase::Pointer
ReadImageHeader(const std::string & path, const std::string & option)
{
  if (!std::filesystem::is_regular_file(path))
  {
    throw InputError(option + " '" + path + "': no such file");
  }
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw InputError(option + " '" + path +
                     "': no ITK image reader recognises this file (NIfTI .nii/.nii.gz, MetaImage .mha/.mhd, NRRD "
                     ".nrrd/.nhdr, PNG are supported)");
  }
  io->SetFileName(path);
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError(option + " '" + path + "': cannot read the image header: " + error.GetDescription());
  }
  return io;
}

ImageInformation
ReadImageInformation(const std::string & path, const std::string & option)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, option);
  ImageInformation information;
  information.Path = path;
  information.Dimension = io->GetNumberOfDimensions();
  // NIfTI stores a 2-D image as 3-D with one slice.
  if (information.Dimension == 3 && io->GetDimensions(2) == 1)
  {
    information.Dimension = 2;
  }
  information.ComponentType = static_cast<int>(io->GetComponentType());
  information.ComponentTypeName = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  information.Components = io->GetNumberOfComponents();
  if (information.Dimension != 2 && information.Dimension != 3)
  {
    throw InputError(option + " '" + path + "': a " + std::to_string(information.Dimension) +
                     "-D image; 2-D and 3-D images are supported");
  }
  // Colour images (a PNG slice with a palette, an RGB photograph) are read as their luminance, as ITK's reader
  // converts them for a scalar image type.
  const auto pixelType = io->GetPixelType();
  information.Colour =
    information.Components > 1 && (pixelType == itk::IOPixelEnum::RGB || pixelType == itk::IOPixelEnum::RGBA);
  if (information.Components != 1 && !information.Colour)
  {
    throw InputError(option + " '" + path + "': has " + std::to_string(information.Components) +
                     " components per pixel; a scalar image is expected");
  }
  for (unsigned int d = 0; d < std::min(3u, io->GetNumberOfDimensions()); ++d)
  {
    information.Geometry.Origin(d) = io->GetOrigin(d);
    information.Geometry.Spacing(d) = io->GetSpacing(d);
    const std::vector<double> axis = io->GetDirection(d);
    for (unsigned int r = 0; r < std::min<std::size_t>(3, axis.size()); ++r)
    {
      information.Geometry.Direction(r, d) = axis[r];
    }
  }
  return information;
}

int
RunReportingErrors(const std::string & command, std::ostream & err, const std::function<int()> & work)
{
  try
  {
    return work();
  }
  catch (const InputError & error)
  {
    err << "foldfree " << command << ": " << error.what() << "\n";
  }
  catch (const itk::ExceptionObject & error)
  {
    err << "foldfree " << command << ": " << ITKErrorMessage(error) << "\n";
  }
  catch (const std::exception & error)
  {
    err << "foldfree " << command << ": " << error.what() << "\n";
  }
  return ExitFailure;
}

void
CheckDistinctPaths(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs)
{
  const auto same = [](const std::string & a, const std::string & b)
  { return std::filesystem::weakly_canonical(a) == std::filesystem::weakly_canonical(b); };
  for (std::size_t i = 0; i < outputs.size(); ++i)
  {
    if (outputs[i].empty())
    {
      continue;
    }
    for (const std::string & input : inputs)
    {
      if (!input.empty() && same(input, outputs[i]))
      {
        throw InputError("output '" + outputs[i] + "' is also an input; choose another output path");
      }
    }
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
    {
      if (!outputs[j].empty() && same(outputs[i], outputs[j]))
      {
        throw InputError("'" + outputs[i] + "' is given for two outputs");
      }
    }
  }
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
