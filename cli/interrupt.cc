#include "cli/interrupt.h"

namespace yawlab::cli {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into it");

extern "C" void OnSigint(int) { g_interrupted.store(true); }

}  // namespace

InterruptScope::InterruptScope() {
  struct sigaction action = {};
  action.sa_handler = OnSigint;
  action.sa_flags = SA_RESTART;  // as std::signal on glibc: a write in progress is not cut short
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_);
}
InterruptScope::~InterruptScope() { sigaction(SIGINT, &previous_, nullptr); }
const std::atomic<bool>& InterruptScope::flag() { return g_interrupted; }
void InterruptScope::Clear() { g_interrupted.store(false); }

}  // namespace yawlab::cli
