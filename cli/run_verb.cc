#include "cli/commands.h"

namespace yawlab::cli {

bool FindVerb(const std::string& verb, VerbFunction* function, const VerbOptions** options) {
  static const std::vector<VerbEntry> kVerbs = {
      {"fit", Fit, &kFitOptions},
      {"tune", Tune, &kTuneOptions},
      {"verify", Verify, &kVerifyOptions},
      {"suite", Suite, &kSuiteOptions},
      {"montecarlo", MonteCarlo, &kMonteCarloOptions},
  };
  return FindLightVerb(verb, function, options) || FindVerbIn(kVerbs, verb, function, options);
}

VerbOutcome RunVerb(const std::string& verb, const std::vector<std::string>& args) {
  VerbFunction function = nullptr;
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
