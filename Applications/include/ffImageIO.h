#pragma once

// The image subcommands' ITK image IO: Registration's checked reading and writing (ffImageFileIO.h), and a progress
// bar following an ITK filter.
#include "ffImageCommandSupport.h"
#include "ffImageFileIO.h"

#include "itkCommand.h"
#include "itkProcessObject.h"

namespace foldfree
{

/** Redraws `bar` on every ProgressEvent of `process`. */
inline void
ObserveProgress(ProgressBar & bar, itk::ProcessObject * process)
{
  process->AddObserver(itk::ProgressEvent(),
                       [&bar, process](const itk::EventObject &) { bar.Update(process->GetProgress()); });
}

} // namespace foldfree
