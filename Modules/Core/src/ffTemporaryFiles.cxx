#include "ffTemporaryFiles.h"

#include <climits>
#include <csignal>
#include <cstring>
#include <mutex>

#include <pthread.h>
#include <unistd.h>

namespace foldfree
{
namespace
{
// Fixed storage: the handler may only read memory that no allocation moves, and call async-signal-safe functions
// (unlink, signal, raise).
constexpr int SlotCount = 256;
char Paths[SlotCount][PATH_MAX];
volatile sig_atomic_t Used[SlotCount];
std::mutex RegistryMutex;

// Signals stay blocked on this thread while a slot changes, so that the handler never sees half a path.
class BlockedSignals
{
public:
  BlockedSignals()
  {
    sigset_t all;
    sigemptyset(&all);
    for (const int signal : { SIGINT, SIGTERM, SIGHUP })
    {
      sigaddset(&all, signal);
    }
    pthread_sigmask(SIG_BLOCK, &all, &m_Previous);
  }
  ~BlockedSignals() { pthread_sigmask(SIG_SETMASK, &m_Previous, nullptr); }
  BlockedSignals(const BlockedSignals &) = delete;
  BlockedSignals &
  operator=(const BlockedSignals &) = delete;

private:
  sigset_t m_Previous;
};

extern "C" void
RemoveTemporaryFilesAndEnd(int signal)
{
  for (int k = 0; k < SlotCount; ++k)
  {
    if (Used[k])
    {
      unlink(Paths[k]);
    }
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}
} // namespace

void
RegisterTemporaryFile(const std::string & path)
{
  if (path.size() >= PATH_MAX)
  {
    return;
  }
  const std::lock_guard<std::mutex> lock(RegistryMutex);
  const BlockedSignals blocked;
  for (int k = 0; k < SlotCount; ++k)
  {
    if (!Used[k])
    {
      std::memcpy(Paths[k], path.c_str(), path.size() + 1);
      Used[k] = 1;
      return;
    }
  }
}

void
UnregisterTemporaryFile(const std::string & path)
{
  const std::lock_guard<std::mutex> lock(RegistryMutex);
  const BlockedSignals blocked;
  for (int k = 0; k < SlotCount; ++k)
  {
    if (Used[k] && path == Paths[k])
    {
      Used[k] = 0;
      return;
    }
  }
}

void
RemoveTemporaryFilesOnSignal()
{
  for (const int signal : { SIGINT, SIGTERM, SIGHUP })
  {
    struct sigaction action
    {
    };
    action.sa_handler = RemoveTemporaryFilesAndEnd;
    sigemptyset(&action.sa_mask);
    // Every handled signal is blocked while one runs: a second Ctrl-C does not interrupt the clean-up.
    for (const int other : { SIGINT, SIGTERM, SIGHUP })
    {
      sigaddset(&action.sa_mask, other);
    }
    action.sa_flags = SA_RESETHAND;
    sigaction(signal, &action, nullptr);
  }
}

} // namespace foldfree
