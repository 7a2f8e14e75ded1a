#include "cli/interrupt.h"

#include <csignal>

namespace yawlab::cli {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into it");

extern "C" void OnSigint(int) { g_interrupted.store(true); }

}  // namespace

InterruptScope::InterruptScope() { std::signal(SIGINT, OnSigint); }
InterruptScope::~InterruptScope() { std::signal(SIGINT, SIG_DFL); }
const std::atomic<bool>& InterruptScope::flag() { return g_interrupted; }

}  // namespace yawlab::cli
