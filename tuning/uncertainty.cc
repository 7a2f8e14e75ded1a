#include "tuning/uncertainty.h"

#include <algorithm>

#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"

namespace yawlab {

std::map<std::string, std::pair<double, double>> UncertaintySet::FactorRanges() const {
  std::map<std::string, std::pair<double, double>> ranges;
  for (const UncertaintyCorner& c : corners) {
    for (const auto& [field, factor] : c.plant_factors) ranges[field] = {factor, factor};
  }
  for (auto& [field, range] : ranges) {
    for (const UncertaintyCorner& c : corners) {
      if (c.scenario_plant) continue;
      const auto it = c.plant_factors.find(field);
      const double f = it == c.plant_factors.end() ? 1.0 : it->second;
      range.first = std::min(range.first, f);
      range.second = std::max(range.second, f);
    }
  }
  return ranges;
}

std::pair<double, double> UncertaintySet::FrictionOffsetRange() const {
  std::pair<double, double> r{0.0, 0.0};
  for (const UncertaintyCorner& c : corners) {
    r.first = std::min(r.first, c.friction_offset);
    r.second = std::max(r.second, c.friction_offset);
  }
  return r;
}

size_t UncertaintySet::NominalCorner() const {
  for (size_t c = 0; c < corners.size(); ++c) {
    const UncertaintyCorner& k = corners[c];
    bool plain = !k.scenario_plant && k.friction_offset == 0.0;
    for (const auto& [field, factor] : k.plant_factors) plain = plain && factor == 1.0;
    if (plain) return c;
  }
  return corners.size();
}

size_t UncertaintySet::AsShippedCorner() const {
  for (size_t c = 0; c < corners.size(); ++c) {
    if (corners[c].AsShipped()) return c;
  }
  return corners.size();
}

UncertaintySet LoadUncertaintySet(const std::string& path, bool require_corners) {
  const nlohmann::json doc = ParseJsonFile(path);
  JsonObjectReader r(doc, path);
  UncertaintySet set;
  set.file = path;
  set.name = r.String("name");
  set.description = r.StringOr("description", "");
  std::vector<std::string> fields;
  VehicleParamsd().Visit(
      [&](const char* name, double&, const FieldInfo&) { fields.push_back(name); });
  std::vector<JsonObjectReader> corners;
  if (require_corners || r.Has("corners")) corners = r.ObjectArray("corners", 1);
  for (JsonObjectReader& c : corners) {
    UncertaintyCorner corner;
    corner.name = c.String("name");
    if (c.Has("plant_factors") && c.Get("plant_factors").is_string()) {
      c.String("plant_factors", {"scenario"});
      corner.scenario_plant = true;
    } else if (c.Has("plant_factors")) {
      JsonObjectReader factors = c.Object("plant_factors");
      for (const std::string& key : factors.Keys()) {
        if (std::find(fields.begin(), fields.end(), key) == fields.end()) {
          const std::string near = NearestName(key, fields);
          throw InputError(path + ": key '" + factors.KeyPath(key) + "': not a vehicle field" +
                           (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
        }
        corner.plant_factors[key] = factors.Number(key, 0.1, 10.0);
      }
      factors.Finish();
    }
    corner.friction_offset = c.NumberOr("friction_offset", 0.0, -1.0, 1.0);
    corner.file = path;
    corner.index = set.corners.size();
    c.Finish();
    set.corners.push_back(corner);
  }
  set.distributions = ReadDistributions(r);
  if (!require_corners && set.distributions.empty()) {
    r.Get("distributions");  // the missing-key error: montecarlo samples the distributions
  }
  r.Finish();
  return set;
}

UncertaintySet NominalOnly() {
  UncertaintySet set;
  set.name = "scenario_plants";
  set.description = "each scenario's own plant, no further corners";
  return set;
}

const std::map<std::string, double>& CornerFactors(const Scenario& scenario,
                                                   const UncertaintyCorner& corner) {
  return corner.scenario_plant ? scenario.plant_factors : corner.plant_factors;
}

Scenario ApplyCorner(const Scenario& scenario, const UncertaintyCorner& corner) {
  Scenario s = scenario;
  s.plant_factors = CornerFactors(scenario, corner);
  s.name = scenario.name + "@" + corner.name;
  CheckVehicle(s.Plant(), corner.file.empty() ? scenario.source_file : corner.file,
               "corners[" + std::to_string(corner.index) + "].plant_factors",
               "the plant's (on scenario " + scenario.name + ")");
  if (corner.friction_offset != 0.0) {
    const auto shift = [&](double mu) { return std::max(0.05, mu + corner.friction_offset); };
    s.friction.mu = shift(s.friction.mu);
    s.friction.mu_after = shift(s.friction.mu_after);
    for (FrictionZone& z : s.friction.zones) z.mu = shift(z.mu);
  }
  return s;
}

}  // namespace yawlab
