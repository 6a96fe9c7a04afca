#include "ffInstructionSet.h"
#include "ffInputError.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cctype>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>

namespace foldfree
{
namespace
{

bool
CPURuns(InstructionSet set)
{
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  __builtin_cpu_init();
  switch (set)
  {
    case InstructionSet::Baseline:
      return true;
    case InstructionSet::X86_64_V3:
      return __builtin_cpu_supports("x86-64-v3");
    case InstructionSet::X86_64_V4:
      return __builtin_cpu_supports("x86-64-v4");
  }
  return false;
#else
  // Only the baseline path is compiled off GCC/x86-64 (ffRadialTermsKernel.cxx).
  return set == InstructionSet::Baseline;
#endif
}

/** What follows the colon on /proc/cpuinfo's first line that begins with `key` (the first CPU's), without the blanks
 * before it; empty where there is no such line. */
std::string
CPUInfoValue(const std::string & key)
{
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
  {
    if (line.rfind(key, 0) == 0)
    {
      const auto value = line.find_first_not_of(" \t", line.find(':') + 1);
      return line.find(':') == std::string::npos || value == std::string::npos ? std::string() : line.substr(value);
    }
  }
  return {};
}

/** Throws InputError, `what` first, when the CPU or the build has no path for `set`. */
void
RequireRunnable(InstructionSet set, const std::string & what)
{
  if (CPURuns(set))
  {
    return;
  }
  std::string runs;
  for (const InstructionSet supported : SupportedInstructionSets())
  {
    runs += (runs.empty() ? "" : ", ") + InstructionSetName(supported);
  }
  throw InputError(what + "instruction set " + InstructionSetName(set) +
                   ": this CPU or build has no such path (it runs " + runs + ")");
}

// -1: not chosen yet; otherwise the InstructionSet's value.
std::atomic<int> chosen{ -1 };
std::mutex choosing;

} // namespace

std::string
InstructionSetName(InstructionSet set)
{
  switch (set)
  {
    case InstructionSet::Baseline:
      return "baseline";
    case InstructionSet::X86_64_V3:
      return "x86-64-v3";
    case InstructionSet::X86_64_V4:
      return "x86-64-v4";
  }
  return "unknown";
}

InstructionSet
ParseInstructionSet(const std::string & text, const std::string & what)
{
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (lower == "baseline" || lower == "default" || lower == "x86-64" || lower == "sse2")
  {
    return InstructionSet::Baseline;
  }
  if (lower == "x86-64-v3" || lower == "v3" || lower == "avx2")
  {
    return InstructionSet::X86_64_V3;
  }
  if (lower == "x86-64-v4" || lower == "v4" || lower == "avx512")
  {
    return InstructionSet::X86_64_V4;
  }
  throw InputError(what + ": '" + text.substr(0, 40) + "' is not an instruction set (baseline, x86-64-v3, x86-64-v4)");
}

std::vector<InstructionSet>
SupportedInstructionSets()
{
  std::vector<InstructionSet> sets;
  for (const InstructionSet set : { InstructionSet::Baseline, InstructionSet::X86_64_V3, InstructionSet::X86_64_V4 })
  {
    if (CPURuns(set))
    {
      sets.push_back(set);
    }
  }
  return sets;
}

void
SetInstructionSet(InstructionSet set)
{
  RequireRunnable(set, "");
  chosen.store(int(set), std::memory_order_relaxed);
}

InstructionSet
ActiveInstructionSet()
{
  const int set = chosen.load(std::memory_order_relaxed);
  if (set >= 0)
  {
    return InstructionSet(set);
  }
  const std::lock_guard<std::mutex> lock(choosing);
  if (chosen.load(std::memory_order_relaxed) < 0)
  {
    const char * const forced = std::getenv("FOLDFREE_INSTRUCTION_SET");
    const InstructionSet picked =
      forced && *forced ? ParseInstructionSet(forced, "FOLDFREE_INSTRUCTION_SET") : SupportedInstructionSets().back();
    RequireRunnable(picked, "FOLDFREE_INSTRUCTION_SET: ");
    chosen.store(int(picked), std::memory_order_relaxed);
  }
  return InstructionSet(chosen.load(std::memory_order_relaxed));
}

std::string
CPUModelName()
{
  return CPUInfoValue("model name");
}

std::vector<std::string>
CPUInstructionSetFlags()
{
  std::istringstream words(CPUInfoValue("flags"));
  const std::vector<std::string> flags{ std::istream_iterator<std::string>(words),
                                        std::istream_iterator<std::string>() };
  std::vector<std::string> found;
  for (const char * wanted :
       { "sse4_2", "avx", "avx2", "fma", "bmi2", "avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl" })
  {
    if (std::find(flags.begin(), flags.end(), wanted) != flags.end())
    {
      found.emplace_back(wanted);
    }
  }
  return found;
}

} // namespace foldfree
