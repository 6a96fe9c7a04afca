#pragma once

#include <string>
#include <vector>

namespace foldfree
{

/** The instruction sets the N x m radial-term loop (ffRadialTermsKernel.h) is compiled for, as x86-64 psABI levels.
 * The best one the CPU runs is taken by default; `FOLDFREE_INSTRUCTION_SET` (read once, at the first kernel call)
 * or SetInstructionSet() forces one, so that each path can be measured and checked on one machine.
 * \ingroup FoldFreeCore
 */
enum class InstructionSet
{
  /** x86-64 (SSE2), or whatever the compiler's default is on other architectures */
  Baseline,
  /** x86-64-v3: AVX2, FMA, BMI2 (Haswell, Zen) */
  X86_64_V3,
  /** x86-64-v4: AVX-512 F/BW/CD/DQ/VL (Skylake-SP, Ice Lake, Zen 4) */
  X86_64_V4
};

/** "baseline", "x86-64-v3", "x86-64-v4" */
std::string
InstructionSetName(InstructionSet set);

/** Reads a name InstructionSetName() gives ("v3"/"v4" and "default" accepted too); throws InputError naming `what`
 * (e.g. the option or variable the text came from) and the names it knows. */
InstructionSet
ParseInstructionSet(const std::string & text, const std::string & what);

/** The sets this build holds a compiled path for and this CPU can run, baseline first. */
std::vector<InstructionSet>
SupportedInstructionSets();

/** The set the kernels use now: the one forced by SetInstructionSet() or FOLDFREE_INSTRUCTION_SET, else the best of
 * SupportedInstructionSets(). Throws InputError when FOLDFREE_INSTRUCTION_SET names an unknown set or one this CPU
 * cannot run (so a forced measurement never silently runs another path). */
InstructionSet
ActiveInstructionSet();

/** Forces `set` for every later kernel call in the process (all threads); throws InputError when the CPU or the build
 * has no such path. */
void
SetInstructionSet(InstructionSet set);

/** The CPU as /proc/cpuinfo names it ("model name"), and the instruction-set flags that decide the path (sse4_2,
 * avx, avx2, fma, bmi2, avx512f, avx512bw, avx512cd, avx512dq, avx512vl) it has; empty where unknown. */
std::string
CPUModelName();

std::vector<std::string>
CPUInstructionSetFlags();

} // namespace foldfree
