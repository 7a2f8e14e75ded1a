// Fuzz target for uncertainty sets (tuning/uncertainty.h): the input is the content of an
// uncertainty file. The loader may reject it only with an InputError; a set it accepts must give
// its factor and friction-offset ranges, and every corner must apply to a shipped scenario and give
// a plant with finite fields. Anything else aborts.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "model/io/errors.h"
#include "model/io/scenario_io.h"
#include "tuning/uncertainty.h"

namespace yawlab {
namespace {

// The scenario the corners are applied to (loaded once).
const Scenario& BaseScenario() {
  static const Scenario* const scenario =
      new Scenario(LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json"));
  return *scenario;
}

void CheckLoaded(const UncertaintySet& set) {
  for (const auto& [field, range] : set.FactorRanges()) {
    if (!(range.first <= range.second)) fuzz::Die("empty factor range for " + field);
  }
  const auto offsets = set.FrictionOffsetRange();
  if (!(offsets.first <= offsets.second)) fuzz::Die("empty friction offset range");
  for (const UncertaintyCorner& corner : set.corners) {
    const Scenario scenario = ApplyCorner(BaseScenario(), corner);
    scenario.Plant().Visit([&](const char* name, const double& value, const FieldInfo&) {
      if (!std::isfinite(value)) fuzz::Die(std::string("non-finite plant field ") + name);
    });
    if (!(scenario.friction.mu >= 0.05)) fuzz::Die("corner friction below the floor of 0.05");
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  yawlab::BaseScenario();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::fuzz::WorkDir() + "/uncertainty.json";
  yawlab::fuzz::WriteFile(path, data, size);
  yawlab::fuzz::ExpectOnlyInputErrors(
      path, [&] { yawlab::CheckLoaded(yawlab::LoadUncertaintySet(path)); });
  return 0;
}
