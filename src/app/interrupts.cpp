#include "reemvs/app/interrupts.hpp"

#include <atomic>

namespace reemvs {

namespace {
std::atomic<int> g_interrupt{0};
extern "C" void onInterrupt(int sig) { g_interrupt.store(sig); }
}  // namespace

int interruptSignal() { return g_interrupt.load(); }
const std::atomic<int>* interruptFlag() { return &g_interrupt; }

InterruptScope::InterruptScope() {
  g_interrupt.store(0);
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

}  // namespace reemvs
