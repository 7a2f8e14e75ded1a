// Fuzz target for uncertainty sets (tuning/uncertainty.h): the input is the content of an
// uncertainty file. The loader may reject it only with an InputError; a set it accepts must give
// its factor and friction-offset ranges, and every corner must apply to a shipped scenario and give
// a plant with finite fields; its distributions' draws must lie in their supports. Loaded both as
// tune does (corners required) and as montecarlo does (distributions required). Anything else
// aborts.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "model/io/errors.h"
#include "sim/io/scenario_io.h"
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
    if (corner.scenario_plant && scenario.plant_factors != BaseScenario().plant_factors) {
      fuzz::Die("a corner with \"plant_factors\": \"scenario\" changed the scenario's factors");
    }
    scenario.Plant().Visit([&](const char* name, const double& value, const FieldInfo&) {
      if (!std::isfinite(value)) fuzz::Die(std::string("non-finite plant field ") + name);
    });
    if (!(scenario.friction.mu >= 0.05)) fuzz::Die("corner friction below the floor of 0.05");
  }
  // Distributions: every draw lies in its support and gives a plant with finite fields (or the
  // sample is impossible: an InputError).
  for (std::uint64_t i = 0; i < 4; ++i) {
    const DrawnSample drawn = DrawSample(set.distributions, 1, i);
    for (size_t k = 0; k < drawn.values.size(); ++k) {
      const UncertaintyDistribution& d = set.distributions[k];
      const double v = drawn.values[k];
      const bool in = d.kind == UncertaintyDistribution::Kind::kDiscrete
                          ? std::find(d.values.begin(), d.values.end(), v) != d.values.end()
                          : v >= d.min && v <= d.max;
      if (!in) fuzz::Die("a draw of " + d.name + " outside its distribution");
    }
    const Scenario scenario = ApplySample(BaseScenario(), set.distributions, drawn);
    scenario.Plant().Visit([&](const char* name, const double& value, const FieldInfo&) {
      if (!std::isfinite(value)) fuzz::Die(std::string("non-finite sampled plant field ") + name);
    });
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
  yawlab::fuzz::ExpectOnlyInputErrors(
      path, [&] { yawlab::CheckLoaded(yawlab::LoadUncertaintySet(path, false)); });
  return 0;
}
