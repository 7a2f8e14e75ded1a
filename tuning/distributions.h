// Distributions in uncertainty files (tuning/uncertainty.h), sampled by `yawlab montecarlo`
// (docs/montecarlo.md). An uncertainty file may have, beside or instead of "corners":
//
//   "distributions": [
//     {"name": "mass", "keys": ["plant_factors.mass_kg", "plant_factors.sprung_mass_kg"],
//      "type": "uniform", "min": 1.0, "max": 1.1},
//     {"name": "mu_offset", "keys": ["road.friction_offset"],
//      "type": "normal", "mean": 0.0, "sigma": 0.05, "min": -0.15, "max": 0.1},
//     {"name": "yaw_rate_bias", "keys": ["sensors.yaw_rate_bias_radps"],
//      "type": "discrete", "values": [-0.01, 0, 0.01], "probabilities": [0.25, 0.5, 0.25]}]
//
// Each sample draws one value per distribution, in the array's order, and sets every key of it to
// that value (so one draw can move fields that belong together). "name" is the value's column in
// samples.csv. The keys:
//   vehicle.FIELD            the nominal vehicle's field (what the controller believes, and the
//                            base of the plant): an absolute value in the field's range
//   plant_factors.FIELD      the plant's factor on FIELD, replacing the scenario's factor for that
//                            field (the others stay as the scenario has them), in [0.1, 10]
//   road.friction_offset     added to every friction value of the road, in [-1, 1]
//   road.friction_factor     multiplies every friction value of the road, in [0.05, 20]
//                            (either way each friction value is then clamped to [0.05, 1.5], the
//                            range of a scenario file)
//   initial_speed_mps        the entry speed, in (0.5, 80]
//   initial_speed_factor     multiplies the scenario's entry speed, in [0.1, 10]
//   sensors.FIELD            a noise or bias of the scenario's sensor model (sim/scenario.h
//                            SensorModel: yaw rate, ay, ax, speed, wheel speeds), in its range
// Types: uniform {min, max} (min <= max); normal {mean, sigma, min, max}: the normal distribution
// truncated to [min, max] (sigma >= 0, min <= mean <= max; sigma 0 is the constant mean); discrete
// {values, probabilities}: as many probabilities as values, each in [0, 1], summing to 1 within
// 1e-9. Every value a distribution can give must lie in the range of each of its keys. Keys are
// applied in the distributions' order, each to every scenario of a run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/io/json_reader.h"
#include "sim/scenario.h"

namespace yawlab {

struct UncertaintyDistribution {
  enum class Kind { kUniform, kNormal, kDiscrete };
  std::string name;
  std::vector<std::string> keys;
  Kind kind = Kind::kUniform;
  double min = 0.0, max = 0.0;                // uniform, normal (the truncation)
  double mean = 0.0, sigma = 0.0;             // normal
  std::vector<double> values, probabilities;  // discrete

  // The value at u in [0, 1): the inverse of the distribution function. Uniform: min + u (max -
  // min); truncated normal: mean + sigma Phi^-1(Phi(a) + u (Phi(b) - Phi(a))) with a, b the
  // standardised bounds (from the upper tail above the median, for accuracy); discrete: the first
  // value whose cumulative probability exceeds u.
  double Quantile(double u) const;
  const char* TypeName() const;
};

// Reads "distributions" of an uncertainty file (the reader of its top-level object).
std::vector<UncertaintyDistribution> ReadDistributions(JsonObjectReader& reader);

// Every valid key (for messages and documentation).
std::vector<std::string> DistributionKeys();

// Sample `index` of `seed`: one value per distribution, and the seed of the sample's sensor noise.
// The stream depends on (seed, index) only: std::mt19937_64 (its output is fixed by the C++
// standard) seeded with a splitmix64 hash of both, and our own transforms of its output
// (std::uniform_real_distribution and std::normal_distribution are not: libstdc++ and libc++ give
// other numbers), so a sample is the same whichever thread or rank draws it.
struct DrawnSample {
  std::vector<double> values;
  unsigned sensor_seed = 0;  // in [0, 2^31 - 1], as a scenario file's sensors.seed
};
DrawnSample DrawSample(const std::vector<UncertaintyDistribution>& distributions,
                       std::uint64_t seed, std::uint64_t index);

// `scenario` with one sample applied (values in the distributions' order); its sensors.seed becomes
// `sensor_seed`. Throws InputError when the sampled scenario is not one a scenario file could hold
// (a plant or nominal vehicle that is physically impossible, an entry speed out of range).
Scenario ApplySample(const Scenario& scenario,
                     const std::vector<UncertaintyDistribution>& distributions,
                     const DrawnSample& sample);

// The standard normal distribution function and its inverse (for p in (0, 1)), to double
// precision: Phi(x) = erfc(-x / sqrt 2) / 2; Phi^-1 by Acklam's rational approximation refined by
// one Halley step.
double NormalCdf(double x);
double NormalQuantile(double p);

}  // namespace yawlab
