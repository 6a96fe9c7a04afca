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
  if (!CPURuns(set))
  {
    std::string runs;
    for (const InstructionSet supported : SupportedInstructionSets())
    {
      runs += (runs.empty() ? "" : ", ") + InstructionSetName(supported);
    }
    throw InputError("instruction set " + InstructionSetName(set) + ": this CPU or build has no such path (it runs " +
                     runs + ")");
  }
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
    if (forced && *forced)
    {
      try
      {
        SetInstructionSet(ParseInstructionSet(forced, "FOLDFREE_INSTRUCTION_SET"));
      }
      catch (const InputError & error)
      {
        const std::string message = error.what();
        throw InputError(message.rfind("FOLDFREE_INSTRUCTION_SET", 0) == 0 ? message
                                                                           : "FOLDFREE_INSTRUCTION_SET: " + message);
      }
    }
    else
    {
      chosen.store(int(SupportedInstructionSets().back()), std::memory_order_relaxed);
    }
  }
  return InstructionSet(chosen.load(std::memory_order_relaxed));
}

std::string
CPUModelName()
{
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
  {
    if (line.rfind("model name", 0) == 0)
    {
      const auto colon = line.find(':');
      return colon == std::string::npos ? std::string() : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return {};
}

std::vector<std::string>
CPUInstructionSetFlags()
{
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  std::vector<std::string> found;
  while (std::getline(cpuinfo, line))
  {
    if (line.rfind("flags", 0) == 0)
    {
      std::istringstream words(line.substr(line.find(':') + 1));
      std::vector<std::string> flags{ std::istream_iterator<std::string>(words), std::istream_iterator<std::string>() };
      for (const char * wanted :
           { "sse4_2", "avx", "avx2", "fma", "bmi2", "avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl" })
      {
        if (std::find(flags.begin(), flags.end(), wanted) != flags.end())
        {
          found.emplace_back(wanted);
        }
      }
      break;
    }
  }
  return found;
}

} // namespace foldfree
