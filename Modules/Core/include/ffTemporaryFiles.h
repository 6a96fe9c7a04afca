#pragma once

#include <string>

namespace foldfree
{

/** Registers a temporary output file that must not outlive the process: an interrupted run (SIGINT, SIGTERM, SIGHUP
 * once RemoveTemporaryFilesOnSignal was called) removes it before it ends, where the destructors that remove it
 * otherwise never run. Up to 256 files at once; more are not registered (and then only their destructors remove
 * them). Thread-safe. \ingroup FoldFreeCore */
void
RegisterTemporaryFile(const std::string & path);

/** The file is committed or removed: a signal leaves it alone. */
void
UnregisterTemporaryFile(const std::string & path);

/** Installs the handlers of SIGINT, SIGTERM and SIGHUP that remove every registered file and then end the process
 * as the signal would (the command line calls it once, first). */
void
RemoveTemporaryFilesOnSignal();

} // namespace foldfree
