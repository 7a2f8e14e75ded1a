#include <exception>

#include "cli/args.h"
#include "cli/commands.h"
#include "model/io/errors.h"
#include "tuning/parallel_map.h"

namespace yawlab::cli {

bool FindVerb(const std::string& verb, int (**function)(const std::vector<std::string>&),
              const VerbOptions** options) {
  struct Entry {
    const char* name;
    int (*function)(const std::vector<std::string>&);
    const VerbOptions* options;
  };
  static const Entry kVerbs[] = {
      {"simulate", Simulate, &kSimulateOptions},
      {"compare", Compare, &kCompareOptions},
      {"fit", Fit, &kFitOptions},
      {"tune", Tune, &kTuneOptions},
      {"verify", Verify, &kVerifyOptions},
      {"suite", Suite, &kSuiteOptions},
      {"montecarlo", MonteCarlo, &kMonteCarloOptions},
  };
  for (const Entry& e : kVerbs) {
    if (verb != e.name) continue;
    if (function != nullptr) *function = e.function;
    if (options != nullptr) *options = e.options;
    return true;
  }
  return false;
}

VerbOutcome RunAsVerb(const std::string& verb, const std::function<int()>& body) {
  VerbOutcome out;
  const auto fail = [&](VerbOutcome::Error error, const std::string& message) {
    out.exit_code = 2;
    out.error = error;
    out.message = "yawlab " + verb + ": " + message;
  };
  try {
    out.exit_code = body();
  } catch (const RankFailure& e) {
    fail(VerbOutcome::Error::kRankFailure, e.what());
  } catch (const UsageError& e) {
    fail(VerbOutcome::Error::kBadInput, e.what());
  } catch (const InputError& e) {
    fail(VerbOutcome::Error::kBadInput, e.what());
  } catch (const std::exception& e) {
    fail(VerbOutcome::Error::kOther, std::string("error: ") + e.what());
  }
  return out;
}

VerbOutcome RunVerb(const std::string& verb, const std::vector<std::string>& args) {
  int (*function)(const std::vector<std::string>&) = nullptr;
  if (!FindVerb(verb, &function, nullptr)) {
    VerbOutcome out;
    out.exit_code = 2;
    out.error = VerbOutcome::Error::kBadInput;
    out.message = "yawlab: unknown verb '" + verb + "'";
    return out;
  }
  return RunAsVerb(verb, [&] { return function(args); });
}

}  // namespace yawlab::cli
