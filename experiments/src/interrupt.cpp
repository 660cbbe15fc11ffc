#include "repmon/experiments/interrupt.hpp"

#include <csignal>

namespace repmon::experiments {
namespace {

// Signal handlers can only reach static state; both are lock-free, which the static_assert pins.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

struct sigaction g_previous_int;
struct sigaction g_previous_term;

extern "C" void OnInterrupt(int signal) {
  g_signal.store(signal);
  g_interrupted.store(true);
}

}  // namespace

ScopedInterruptHandler::ScopedInterruptHandler() {
  g_interrupted.store(false);
  g_signal.store(0);
  struct sigaction action = {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the second signal takes the default action and ends the process at once.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

std::atomic<bool>& InterruptFlag() {
  return g_interrupted;
}

int InterruptSignal() {
  return g_signal.load();
}

}  // namespace repmon::experiments
