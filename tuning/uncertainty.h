// Uncertainty sets (data/uncertainty/*.json): the plants a controller must cope with, as corners
// relative to the nominal vehicle. `yawlab tune` runs every scenario on every corner; `yawlab
// verify` bounds the model error over the box the corners span.
//
//   {"name": ..., "description": ...,
//    "corners": [{"name": "nominal", "plant_factors": {}, "friction_offset": 0.0},
//                {"name": "mass+10%", "plant_factors": {"mass_kg": 1.1, "sprung_mass_kg": 1.1}},
//                ...]}
// A corner replaces the scenario's own plant_factors (it defines the plant relative to the
// nominal vehicle) and adds friction_offset to every friction value of the road (floored at 0.05).
// "plant_factors": "scenario" keeps the scenario's own factors instead: with no friction offset,
// that corner is each scenario as shipped (the `_as_shipped` requirements of a design spec read
// it). Its factors are the scenarios', so FactorRanges leaves it out.
// The shipped default (docs/tuning.md, "Uncertainty sets"): the nominal plant and the corners +10 %
// mass, +15 % yaw inertia, -15 % tire stiffness, each at the scenario's mu and at mu - 0.1: eight
// corners. A file may also (or instead) hold "distributions" (tuning/distributions.h): what `yawlab
// montecarlo` samples. tune and verify use the corners only, montecarlo the distributions only.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "tuning/distributions.h"

namespace yawlab {

struct UncertaintyCorner {
  std::string name;
  std::map<std::string, double> plant_factors;
  bool scenario_plant = false;  // "plant_factors": "scenario": the scenario's own factors kept
  double friction_offset = 0.0;
  // The scenario exactly as shipped: its own plant and road.
  bool AsShipped() const { return scenario_plant && friction_offset == 0.0; }
  std::string file;  // the uncertainty file it came from, for messages
  size_t index = 0;  // its place in "corners"
};

struct UncertaintySet {
  std::string name;
  std::string description;
  std::string file;
  std::vector<UncertaintyCorner> corners;
  std::vector<UncertaintyDistribution> distributions;
  // The box the corners span: per vehicle field the smallest and largest factor (1 where a corner
  // leaves the field alone; corners that keep the scenario's plant are left out), and the friction
  // offsets.
  std::map<std::string, std::pair<double, double>> FactorRanges() const;
  std::pair<double, double> FrictionOffsetRange() const;
  // The first corner without factors or friction offset (the nominal plant: corners replace the
  // scenario's factors), and the first that is each scenario as shipped; corners.size() if none.
  size_t NominalCorner() const;
  size_t AsShippedCorner() const;
};

// Loads an uncertainty file. "corners" is required (at least one) when `require_corners`, as tune
// and verify need; else ("yawlab montecarlo") "distributions" is.
UncertaintySet LoadUncertaintySet(const std::string& path, bool require_corners = true);
// Only the nominal plant (no corners beyond the scenario itself): what tune uses without a file.
UncertaintySet NominalOnly();
// The scenario as seen on `corner`. Throws InputError, naming the uncertainty file and the corner's
// key path, when the corner makes the scenario's plant physically impossible (a sprung mass above
// the total, a roll mass matrix that is not positive definite: the checks of a vehicle file).
Scenario ApplyCorner(const Scenario& scenario, const UncertaintyCorner& corner);
// The plant factors of `scenario` on `corner`: the corner's, or the scenario's own where the corner
// keeps them (what ApplyCorner sets, without its checks).
const std::map<std::string, double>& CornerFactors(const Scenario& scenario,
                                                   const UncertaintyCorner& corner);

}  // namespace yawlab
