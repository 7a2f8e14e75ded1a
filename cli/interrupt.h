// Ctrl-C for the long commands (tune, fit): while an InterruptScope lives, SIGINT sets a flag the
// search polls instead of killing the process, so the command ends at its next step and writes the
// best result so far. Out of scope, SIGINT kills as usual (a second Ctrl-C during the final write
// would otherwise be lost).
#pragma once

#include <atomic>

namespace yawlab::cli {

class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  // The flag SIGINT sets; never cleared within one process.
  static const std::atomic<bool>& flag();
  static bool requested() { return flag().load(); }
};

}  // namespace yawlab::cli
