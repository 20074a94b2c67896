#pragma once
// SIGINT and SIGTERM recorded, not acted on, for as long as an InterruptScope
// lives: a run or a sweep polls interruptSignal() and ends itself cleanly
// (files written, workers stopped).  The previous handlers come back after.
#include <signal.h>

#include <atomic>

namespace reemvs {

// The signal that asked to stop (SIGINT, SIGTERM) since the latest scope
// began, 0 while none did.
int interruptSignal();
// The same, as the flag RunOptions::interrupt polls.
const std::atomic<int>* interruptFlag();

class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace reemvs
