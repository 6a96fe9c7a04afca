#pragma once

// Wall-clock seconds since a start, for the "seconds" of results and reports.
#include <chrono>

namespace foldfree
{

inline double
SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace foldfree
