#pragma once
// Graceful stop on SIGINT and SIGTERM. While a ScopedInterruptHandler lives, the first such signal
// only raises a flag that long loops poll (they then throw Interrupted and keep what finished);
// a second signal kills the process the usual way, for a user who does not want to wait.

#include <atomic>

namespace repmon::experiments {

class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler();
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;
};

/// The flag the handler raises (also usable by tests to simulate a signal).
std::atomic<bool>& InterruptFlag();
/// The signal that raised the flag, 0 when none did.
int InterruptSignal();

}  // namespace repmon::experiments
