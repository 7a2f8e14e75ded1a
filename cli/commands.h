// The yawlab verbs. Each returns the process exit code: 0 success, 1 a failed check (or a run that
// diverged), 2 bad usage or bad input.
#pragma once

#include <string>
#include <vector>

namespace yawlab::cli {

// Where the shipped data lives: YAWLAB_DATA_DIR in the environment; else, for an installed command,
// ../share/yawlab/data beside its binary; else the source tree's data/ (compiled in).
std::string DataDir();

int Simulate(const std::vector<std::string>& args);
int Compare(const std::vector<std::string>& args);
int Fit(const std::vector<std::string>& args);
int Tune(const std::vector<std::string>& args);
int Verify(const std::vector<std::string>& args);
int Suite(const std::vector<std::string>& args);
int MonteCarlo(const std::vector<std::string>& args);

}  // namespace yawlab::cli
