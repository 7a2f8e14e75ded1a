#include "tuning/distributions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/io/errors.h"
#include "model/io/vehicle_io.h"

namespace yawlab {
namespace {

constexpr double kMinMu = 0.05;
constexpr double kMaxMu = 1.5;
constexpr double kProbabilityTolerance = 1e-9;

// What a key sets, and the range its values must lie in.
struct Target {
  enum Kind {
    kVehicle,
    kPlantFactor,
    kFrictionOffset,
    kFrictionFactor,
    kSpeed,
    kSpeedFactor,
    kSensor
  } kind;
  std::string field;  // the vehicle or sensor field
  double lo, hi;
  std::string unit;
};

std::vector<Target> AllTargets() {
  std::vector<Target> targets;
  VehicleParamsd().Visit([&](const char* name, double&, const FieldInfo& info) {
    targets.push_back({Target::kVehicle, name, info.min, info.max, info.unit});
    targets.push_back({Target::kPlantFactor, name, 0.1, 10.0, ""});
  });
  targets.push_back({Target::kFrictionOffset, "", -1.0, 1.0, ""});
  targets.push_back({Target::kFrictionFactor, "", 0.05, 20.0, ""});
  targets.push_back({Target::kSpeed, "", 0.5, 80.0, "m/s"});
  targets.push_back({Target::kSpeedFactor, "", 0.1, 10.0, ""});
  SensorModel().VisitFields([&](const char* name, double&, double lo, double hi, const char* unit) {
    targets.push_back({Target::kSensor, name, lo, hi, unit});
  });
  return targets;
}

std::string KeyOf(const Target& t) {
  switch (t.kind) {
    case Target::kVehicle:
      return "vehicle." + t.field;
    case Target::kPlantFactor:
      return "plant_factors." + t.field;
    case Target::kFrictionOffset:
      return "road.friction_offset";
    case Target::kFrictionFactor:
      return "road.friction_factor";
    case Target::kSpeed:
      return "initial_speed_mps";
    case Target::kSpeedFactor:
      return "initial_speed_factor";
    case Target::kSensor:
      return "sensors." + t.field;
  }
  return "?";
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = AllTargets();
  return targets;
}

const Target* FindTarget(const std::string& key) {
  for (const Target& t : Targets()) {
    if (KeyOf(t) == key) return &t;
  }
  return nullptr;
}

void ApplyKey(const Target& t, double v, Scenario* s) {
  const auto friction = [&](bool offset) {
    const auto f = [&](double mu) { return std::clamp(offset ? mu + v : mu * v, kMinMu, kMaxMu); };
    s->friction.mu = f(s->friction.mu);
    s->friction.mu_after = f(s->friction.mu_after);
    for (FrictionZone& z : s->friction.zones) z.mu = f(z.mu);
  };
  switch (t.kind) {
    case Target::kVehicle:
      s->vehicle.Visit([&](const char* name, double& field, const FieldInfo&) {
        if (t.field == name) field = v;
      });
      break;
    case Target::kPlantFactor:
      s->plant_factors[t.field] = v;
      break;
    case Target::kFrictionOffset:
      friction(true);
      break;
    case Target::kFrictionFactor:
      friction(false);
      break;
    case Target::kSpeed:
      s->initial_speed_mps = v;
      break;
    case Target::kSpeedFactor:
      s->initial_speed_mps *= v;
      break;
    case Target::kSensor:
      s->sensors.VisitFields([&](const char* name, double& field, double, double, const char*) {
        if (t.field == name) field = v;
      });
      break;
  }
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The keys of one distribution: each a known target, none set by an earlier distribution. Narrows
// [*lo, *hi] to the range every key accepts.
std::vector<std::string> ReadKeys(JsonObjectReader& d, std::vector<std::string>* taken, double* lo,
                                  double* hi, std::string* unit) {
  const nlohmann::json& keys = d.Get("keys");
  if (!keys.is_array() || keys.empty()) {
    d.Fail("keys",
           "expected a non-empty array of key names (e.g. [\"plant_factors.mass_kg\"]), got " +
               keys.dump());
  }
  std::vector<std::string> out;
  for (size_t k = 0; k < keys.size(); ++k) {
    const std::string at = "keys[" + std::to_string(k) + "]";
    if (!keys[k].is_string()) d.Fail(at, "expected a key name (a string), got " + keys[k].dump());
    const std::string key = keys[k].get<std::string>();
    const Target* t = FindTarget(key);
    if (t == nullptr) {
      const std::string near = NearestName(key, DistributionKeys());
      d.Fail(at, "unknown key '" + key + "'" +
                     (near.empty() ? std::string(" (see tuning/distributions.h)")
                                   : " (did you mean '" + near + "'?)"));
    }
    if (std::find(taken->begin(), taken->end(), key) != taken->end()) {
      d.Fail(at, "'" + key + "' is already set by an earlier distribution");
    }
    taken->push_back(key);
    out.push_back(key);
    *lo = std::max(*lo, t->lo);
    *hi = std::min(*hi, t->hi);
    if (unit->empty()) *unit = t->unit;
  }
  if (*lo > *hi) d.Fail("keys", "these keys have no value in common (their ranges do not overlap)");
  return out;
}

// min and max, min <= max, each in [lo, hi].
void ReadBounds(JsonObjectReader& d, double lo, double hi, const std::string& unit,
                UncertaintyDistribution* out) {
  out->min = d.Number("min", lo, hi, unit);
  out->max = d.Number("max", lo, hi, unit);
  if (out->min > out->max) {
    d.Fail("max", "expected max >= min = " + FormatNumberForMessage(out->min) + ", got " +
                      FormatNumberForMessage(out->max));
  }
}

UncertaintyDistribution ReadDistribution(JsonObjectReader& d, std::vector<std::string>* taken,
                                         std::vector<std::string>* names) {
  UncertaintyDistribution out;
  out.name = d.String("name");
  if (out.name.empty() || out.name.find_first_of(",\"\n\r ") != std::string::npos) {
    d.Fail("name",
           "expected a name without commas, quotes or spaces (it is a samples.csv "
           "column), got \"" +
               out.name + "\"");
  }
  if (std::find(names->begin(), names->end(), out.name) != names->end()) {
    d.Fail("name", "'" + out.name + "' names an earlier distribution too");
  }
  names->push_back(out.name);
  double lo = -1e300, hi = 1e300;
  std::string unit;
  out.keys = ReadKeys(d, taken, &lo, &hi, &unit);
  const std::string type = d.String("type", {"uniform", "normal", "discrete"});
  if (type == "uniform") {
    out.kind = UncertaintyDistribution::Kind::kUniform;
    ReadBounds(d, lo, hi, unit, &out);
  } else if (type == "normal") {
    out.kind = UncertaintyDistribution::Kind::kNormal;
    const nlohmann::json& sigma = d.Get("sigma");
    if (sigma.is_number() && !sigma.is_boolean() && sigma.get<double>() < 0.0) {
      d.Fail("sigma", "expected a standard deviation >= 0, got " +
                          FormatNumberForMessage(sigma.get<double>()));
    }
    out.sigma = d.Number("sigma", 0.0, 1e300, unit);
    ReadBounds(d, lo, hi, unit, &out);
    out.mean = d.Number("mean", lo, hi, unit);
    if (out.mean < out.min || out.mean > out.max) {
      d.Fail("mean", "expected a mean within [min, max] = [" + FormatNumberForMessage(out.min) +
                         ", " + FormatNumberForMessage(out.max) + "], got " +
                         FormatNumberForMessage(out.mean));
    }
  } else {
    out.kind = UncertaintyDistribution::Kind::kDiscrete;
    out.values = d.NumberArray("values", lo, hi, unit, 1);
    out.probabilities = d.NumberArray("probabilities", 0.0, 1.0, "", 1);
    if (out.probabilities.size() != out.values.size()) {
      d.Fail("probabilities", "expected " + std::to_string(out.values.size()) +
                                  " probabilities (one per value), got " +
                                  std::to_string(out.probabilities.size()));
    }
    double sum = 0.0;
    for (double p : out.probabilities) sum += p;
    if (!(std::abs(sum - 1.0) <= kProbabilityTolerance)) {
      d.Fail("probabilities",
             fmt::format("the probabilities sum to {:.12g}, expected 1 (within 1e-9)", sum));
    }
  }
  d.Finish();
  return out;
}

}  // namespace

std::vector<std::string> DistributionKeys() {
  std::vector<std::string> keys;
  for (const Target& t : Targets()) keys.push_back(KeyOf(t));
  return keys;
}

std::vector<UncertaintyDistribution> ReadDistributions(JsonObjectReader& reader) {
  std::vector<UncertaintyDistribution> out;
  if (!reader.Has("distributions")) return out;
  std::vector<std::string> taken, names;
  for (JsonObjectReader& d : reader.ObjectArray("distributions", 1)) {
    out.push_back(ReadDistribution(d, &taken, &names));
  }
  return out;
}

const char* UncertaintyDistribution::TypeName() const {
  switch (kind) {
    case Kind::kUniform:
      return "uniform";
    case Kind::kNormal:
      return "normal";
    case Kind::kDiscrete:
      return "discrete";
  }
  return "?";
}

double UncertaintyDistribution::Quantile(double u) const {
  switch (kind) {
    case Kind::kUniform:
      return std::min(max, min + u * (max - min));
    case Kind::kNormal: {
      if (!(sigma > 0.0) || min == max) return mean;
      const double a = (min - mean) / sigma, b = (max - mean) / sigma;
      const double pa = NormalCdf(a), pb = NormalCdf(b);
      const double p = pa + u * (pb - pa);
      double x;
      if (p <= 0.5) {
        x = p > 0.0 ? NormalQuantile(p) : a;
      } else {  // through the upper tail: 1 - p loses the digits there
        const double q = (1.0 - u) * NormalCdf(-a) + u * NormalCdf(-b);
        x = q > 0.0 ? -NormalQuantile(q) : b;
      }
      return std::clamp(mean + sigma * std::clamp(x, a, b), min, max);
    }
    case Kind::kDiscrete: {
      double cumulative = 0.0;
      size_t last = 0;
      for (size_t k = 0; k < values.size(); ++k) {
        if (probabilities[k] <= 0.0) continue;
        last = k;
        cumulative += probabilities[k];
        if (u < cumulative) return values[k];
      }
      return values[last];  // u beyond a sum a little under 1
    }
  }
  return mean;
}

DrawnSample DrawSample(const std::vector<UncertaintyDistribution>& distributions,
                       std::uint64_t seed, std::uint64_t index) {
  std::mt19937_64 engine(SplitMix64(SplitMix64(seed) + index));
  DrawnSample sample;
  for (const UncertaintyDistribution& d : distributions) {
    const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;  // [0, 1), 53 bits
    sample.values.push_back(d.Quantile(u));
  }
  sample.sensor_seed = static_cast<unsigned>(engine() >> 33);
  return sample;
}

Scenario ApplySample(const Scenario& scenario,
                     const std::vector<UncertaintyDistribution>& distributions,
                     const DrawnSample& sample) {
  Scenario s = scenario;
  for (size_t k = 0; k < distributions.size(); ++k) {
    for (const std::string& key : distributions[k].keys) {
      ApplyKey(*FindTarget(key), sample.values.at(k), &s);
    }
  }
  s.sensors.seed = sample.sensor_seed;
  CheckVehicle(s.vehicle, scenario.source_file, "vehicle", "the sampled nominal vehicle's");
  CheckVehicle(s.Plant(), scenario.source_file, "plant_factors", "the sampled plant's");
  if (!(s.initial_speed_mps > 0.5 && s.initial_speed_mps <= 80.0)) {
    throw InputError(scenario.source_file + ": key 'initial_speed_mps': the sampled entry speed " +
                     FormatNumberForMessage(s.initial_speed_mps) + " m/s is outside (0.5, 80]");
  }
  return s;
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double p_low = 0.02425;
  double x;
  if (p < p_low || p > 1.0 - p_low) {
    const double q = std::sqrt(-2.0 * std::log(p < p_low ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - p_low) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step on Phi(x) - p: from Acklam's 1.15e-9 to double precision.
  const double e = NormalCdf(x) - p;
  const double sqrt_2pi = 2.50662827463100050242;
  const double u = e * sqrt_2pi * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

}  // namespace yawlab
