// The yawlab verbs. Each returns the process exit code: 0 success, 1 a failed check (or a run that
// diverged), 2 bad usage or bad input.
//
// Two libraries: yawlab_commands_light holds the verbs that need neither MPI, Ceres nor NLopt
// (simulate, compare) and the command-line driver; yawlab_commands adds every other verb. The
// command (cli/main.cc) links only the first, and runs the program yawlab-verbs
// (cli/verbs_main.cc), which links the second, for the other verbs; the Python module (python/)
// links both.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cli/args.h"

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

// Each verb's command line (cli/args.h): its options and its --help.
extern const VerbSpec kSimulateSpec, kCompareSpec, kFitSpec, kTuneSpec, kVerifySpec, kSuiteSpec,
    kMonteCarloSpec;

using VerbFunction = int (*)(const std::vector<std::string>&);
struct VerbEntry {
  const char* name;
  VerbFunction function;
  const VerbSpec* spec;
};
// The entry `verb` of `table`: its function and command line (each when not null); false when
// none.
bool FindVerbIn(const std::vector<VerbEntry>& table, const std::string& verb,
                VerbFunction* function, const VerbSpec** spec);
// ... of the light verbs (yawlab_commands_light), and of every verb (yawlab_commands).
bool FindLightVerb(const std::string& verb, VerbFunction* function, const VerbSpec** spec);
bool FindVerb(const std::string& verb, VerbFunction* function, const VerbSpec** spec);

// How a verb ended, as the command line reports it.
struct VerbOutcome {
  enum class Error {
    kNone,         // the verb returned `exit_code`
    kBadInput,     // a UsageError or an InputError (bad usage, a bad file): exit code 2
    kOther,        // any other exception (e.g. an output that cannot be written): exit code 2
    kRankFailure,  // an MPI rank failed (tuning/parallel_map.h RankFailure): exit code 2
  };
  int exit_code = 0;
  Error error = Error::kNone;
  std::string message;  // what the command prints to stderr, e.g. "yawlab simulate: FILE: ..."
};

// Runs `body` as the command runs verb `verb`: its exceptions become exit code 2 and the message.
VerbOutcome RunAsVerb(const std::string& verb, const std::function<int()>& body);
// `yawlab VERB ARGS...` in-process. An unknown verb is kBadInput.
VerbOutcome RunVerb(const std::string& verb, const std::vector<std::string>& args);

// `yawlab ARGS...` (without the program name) as the command runs it, finding the verb with
// `find`: the usage (exit code 2 without arguments, 0 for --help), --version, an unknown verb
// (2), else the verb's outcome printed to stderr and its exit code.
using FindVerbFunction = bool (*)(const std::string&, VerbFunction*, const VerbSpec**);
int RunCommandLine(const std::vector<std::string>& args, FindVerbFunction find);

// True when `yawlab ARGS...` needs the verbs program: a verb other than the light ones, or any
// command line under an MPI launcher (the program holds the MPI session).
bool NeedsVerbsProgram(const std::vector<std::string>& args);

}  // namespace yawlab::cli
