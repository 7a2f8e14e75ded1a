#include "cli/args.h"
#include "cli/commands.h"

namespace yawlab::cli {

// Placeholder until the verb lands: a clear usage error, never a silent success.
int Tune(const std::vector<std::string>&) {
  throw UsageError("'tune' is not available in this build yet");
}

}  // namespace yawlab::cli
