// Ctrl-C for the long commands (tune, fit): while an InterruptScope lives, SIGINT sets a flag the
// search polls instead of killing the process, so the command ends at its next step and writes the
// best result so far. Out of scope, SIGINT does what it did before the scope: in the command it
// kills as usual (a second Ctrl-C during the final write would otherwise be lost); in the Python
// module (python/), which holds a scope of its own over a whole command, it sets the same flag, and
// after the command the interpreter's own handler is back.
#pragma once

#include <signal.h>

#include <atomic>

namespace yawlab::cli {

class InterruptScope {
 public:
  InterruptScope();   // installs the handler that sets the flag
  ~InterruptScope();  // puts back the handler there was before (all of it: flags, mask)
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  // The flag SIGINT sets. The command never clears it (one command per process).
  static const std::atomic<bool>& flag();
  static bool requested() { return flag().load(); }
  // Clears the flag: a process that runs several commands (the Python module) starts each one
  // with no interrupt requested.
  static void Clear();

 private:
  struct sigaction previous_;
};

}  // namespace yawlab::cli
