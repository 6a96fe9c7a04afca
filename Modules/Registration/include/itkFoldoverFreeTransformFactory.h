#ifndef itkFoldoverFreeTransformFactory_h
#define itkFoldoverFreeTransformFactory_h

#include "itkFoldoverFreeRBFTransform.h"

#include "itkTransformFactory.h"

#include <mutex>

namespace itk
{

/** Registers FoldoverFreeRBFTransform (double, 2-D and 3-D) with itk::TransformFactory, so that
 * itk::TransformFileReader can create it from an .h5, .tfm or .txt file ("FoldoverFreeRBFTransform_double_3_3").
 * Debian's ITK has no module factory-registration manager for FoldFree: call this once before reading transform files
 * (calling it again does nothing). ITK's own transforms need no registration.
 * \ingroup FoldFreeRegistration
 */
inline void
RegisterFoldoverFreeTransforms()
{
  static std::once_flag registered;
  std::call_once(registered,
                 []
                 {
                   TransformFactory<FoldoverFreeRBFTransform<double, 2>>::RegisterTransform();
                   TransformFactory<FoldoverFreeRBFTransform<double, 3>>::RegisterTransform();
                 });
}

} // namespace itk

#endif
