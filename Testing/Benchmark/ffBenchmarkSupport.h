#pragma once

// What the benchmarks share: the machine's state next to the figures.
#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace foldfree::benchmark
{

/** Peak resident set size of this process so far, MB (Linux reports ru_maxrss in KiB). */
inline double
PeakRSSMegabytes()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

/** /proc/loadavg's 1, 5 and 15 minute averages: a loaded machine's times are not comparable. */
inline std::string
LoadAverage()
{
  std::ifstream file("/proc/loadavg");
  double one = 0.0;
  double five = 0.0;
  double fifteen = 0.0;
  file >> one >> five >> fifteen;
  std::ostringstream text;
  text << one << " " << five << " " << fifteen;
  return text.str();
}

} // namespace foldfree::benchmark
