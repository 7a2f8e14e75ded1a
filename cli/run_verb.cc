#include "cli/commands.h"

namespace yawlab::cli {

bool FindVerb(const std::string& verb, VerbFunction* function, const VerbSpec** spec) {
  static const std::vector<VerbEntry> kVerbs = {
      {"fit", Fit, &kFitSpec},
      {"tune", Tune, &kTuneSpec},
      {"verify", Verify, &kVerifySpec},
      {"suite", Suite, &kSuiteSpec},
      {"montecarlo", MonteCarlo, &kMonteCarloSpec},
  };
  return FindLightVerb(verb, function, spec) || FindVerbIn(kVerbs, verb, function, spec);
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
