#pragma once

#include <stdexcept>
#include <string>

namespace foldfree
{

/** \class InputError
 * \brief Thrown when the caller's input cannot be used (coincident or degenerate constraint points, NaN, count
 * mismatch, invalid kernel parameters, unreadable files). The message names the offending item.
 * \ingroup FoldFreeCore
 */
class InputError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

} // namespace foldfree
