// The yawlab verbs. Each returns the process exit code: 0 success, 1 a failed check (or a run that
// diverged), 2 bad usage or bad input. They are the library yawlab_commands, which the command
// (cli/main.cc) and the Python module (python/) both run.
#pragma once

#include <functional>
#include <set>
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

// A verb's options (cli/args.h): those that take a value and the flags, without the "--".
struct VerbOptions {
  std::set<std::string> valued;
  std::set<std::string> flags;
};
extern const VerbOptions kSimulateOptions, kCompareOptions, kFitOptions, kTuneOptions,
    kVerifyOptions, kSuiteOptions, kMonteCarloOptions;

// The function and options of `verb` ("simulate", "fit", ...); false when there is no such verb.
bool FindVerb(const std::string& verb, int (**function)(const std::vector<std::string>&),
              const VerbOptions** options);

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

}  // namespace yawlab::cli
