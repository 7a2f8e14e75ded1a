// Design specifications (data/tune/*.json): a requirement-driven tuning problem for
// `yawlab tune --spec FILE` (docs/tuning-to-standards.md). What to vary, what to run, what it
// costs and which requirements are hard constraints. Every key is checked strictly
// (model/io/json_reader.h); paths are relative to the spec file's folder. The format:
//
//   name, description    strings (name required)
//   start_controller     controller file to start from (required)
//   variables            [{path, min, max, log_scale (default false)}, ...], at least one; path
//                        is a numeric controller key of the start controller's type, as in
//                        NumericFields (control/io/controller_io.h), e.g. "upper_layer.k1_radps";
//                        min < max, and min > 0 when log_scale
//   evaluation           {scenarios: [files], uncertainty: file (optional; its corners apply to
//                         the scenarios, not to the standard tests),
//                         standard_tests: {base_scenario: file (default
//                           DATA/scenarios/standard/base_80kmh_mu1.json: vehicle, plant and road of
//                           every standard test),
//                           fmvss126: {} (the SIS for A and the whole sine-with-dwell series;
//                             optional max_amplitude_deg, default 300 as in the standard: a
//                             smaller one ends the series there, for quick tests only),
//                           iso3888: [{part: 1 | 2, mu: friction}, ...] (highest entry speed),
//                           iso3888_driver: "lq_preview" (default) | "preview" (who drives
//                             them: validation/iso3888.h, LaneChangeDriver),
//                           iso7401: {} (step steer at 4 m/s^2, the uncontrolled car's angle),
//                           iso4138: {} (the suite's ramp: 80 km/h held, 0.5 deg/s up to twice
//                             the uncontrolled car's A, validation/iso7401.h)}}
//                        a name in standard_tests other than these is an error naming it
//   cost_weights         {yaw_rate_rms, sideslip_violation, brake_effort, afs_effort, chattering,
//                         speed_loss} (tuning/cost.h; absent terms keep their defaults)
//   requirements         (each optional; each needs the test it reads in the evaluation set)
//                        fmvss126_compliant: bool, every SWD run passes in both directions (a run
//                          that spins, peak |beta| >= 15 deg, or does not complete, fails)
//                        iso3888_margin_kmh: number, per ISO 3888 case the highest entry speed
//                          passed >= the uncontrolled car's + this; or {iso3888_1: number,
//                          iso3888_2: number}, a margin per part (both required)
//                        no_spin: "all" or [scenario names], peak |beta| below the scenario's
//                          spin_beta_deg on every uncertainty corner
//                        max_wheel_lock_s: number, the longest wheel lock of any scenario run and
//                          any SWD run
//                        peak_beta_rad: {scenario name: limit}, on every corner
//                        peak_beta_rad_nominal_plant: {scenario name: limit}, on the corner
//                          without factors or friction offset: corners replace the scenario's
//                          plant factors, so that is the nominal plant (none such: every corner)
//                        yaw_rate_rms_radps_nominal_plant: {scenario name: limit}, the RMS of the
//                          yaw rate's error from the scenario's reference (rad/s), on that corner
//                        peak_beta_rad_as_shipped, yaw_rate_rms_radps_as_shipped: the same, on the
//                          scenario as shipped: the corner with "plant_factors": "scenario" and no
//                          friction offset (tuning/uncertainty.h), which the uncertainty set must
//                          hold (without an uncertainty set every run is the scenario as shipped)
//                        iso7401_yaw_gain_of: "uncontrolled" (default) or "neutral_steer": what
//                          the floor below is a fraction of; a neutral-steer car's gain is
//                          vx/(l*i_s) at the test speed (the nominal vehicle's wheelbase and
//                          steering ratio), which an oversteering car's own gain exceeds
//                        iso7401_yaw_gain_floor: fraction, the steady-state yaw-rate gain of the
//                          step steer >= this times the uncontrolled car's
//                        iso4138_max_ay_floor: fraction, the largest |ay| of the ISO 4138 ramp
//                          >= this times the uncontrolled car's: the steady grip the controller
//                          leaves the driver
//                        scenario names are the scenario files' `name`s; one not in the
//                        evaluation set is an error naming the key
//   search               {algorithm "GLOBAL+LOCAL" (default GN_ISRES+LN_BOBYQA), max_evaluations,
//                         seed, time_budget_s (0 = none), global_share (default 0.7),
//                         fmvss126_critical_runs (default 8: how many of the SWD runs the search
//                         evaluates, standards_evaluation.h)}
// The command line's --max-evals, --seed, --algorithm and --time-budget-s override `search`.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario.h"
#include "tuning/cost.h"
#include "tuning/tune.h"
#include "tuning/uncertainty.h"
#include "validation/iso3888.h"

namespace yawlab {

struct Iso3888Case {
  int part = 1;  // 1: ISO 3888-1 double lane change, 2: ISO 3888-2 obstacle avoidance
  double mu = 1.0;
};

struct DesignRequirements {
  bool fmvss126_compliant = false;
  bool has_iso3888_margin = false;
  std::array<double, 2> iso3888_margin_kmh{0.0, 0.0};  // ISO 3888-1, ISO 3888-2
  double Iso3888MarginKmh(int part) const { return iso3888_margin_kmh[part == 2 ? 1 : 0]; }
  std::vector<std::string> no_spin;  // scenario names ("all" expanded)
  bool has_max_wheel_lock = false;
  double max_wheel_lock_s = 0.0;
  std::vector<std::pair<std::string, double>> peak_beta_rad;  // in key order
  std::vector<std::pair<std::string, double>> peak_beta_rad_nominal_plant;
  std::vector<std::pair<std::string, double>> yaw_rate_rms_radps_nominal_plant;
  std::vector<std::pair<std::string, double>> peak_beta_rad_as_shipped;
  std::vector<std::pair<std::string, double>> yaw_rate_rms_radps_as_shipped;
  bool has_iso7401_gain_floor = false;
  double iso7401_yaw_gain_floor = 0.0;
  bool iso7401_gain_of_neutral_steer = false;  // iso7401_yaw_gain_of: "neutral_steer"
  bool has_iso4138_max_ay_floor = false;
  double iso4138_max_ay_floor = 0.0;
};

struct DesignSearch {
  std::string global_algorithm = "GN_ISRES";
  std::string local_algorithm = "LN_BOBYQA";
  int max_evaluations = 300;
  unsigned seed = 1;
  double time_budget_s = 0.0;
  double global_share = 0.7;
  int fmvss126_critical_runs = 8;
};

struct DesignSpec {
  std::string file;
  std::string name;
  std::string description;
  std::string start_controller;  // resolved path
  std::vector<TuneVariable> variables;
  std::vector<Scenario> scenarios;
  UncertaintySet uncertainty;  // NominalOnly() when the spec names none
  Scenario base;               // the standard tests' base scenario
  bool fmvss126 = false;
  double fmvss126_max_amplitude_deg = 300.0;
  std::vector<Iso3888Case> iso3888;
  LaneChangeDriver iso3888_driver = LaneChangeDriver::kLqPreview;
  bool iso7401 = false;
  bool iso4138 = false;
  CostWeights weights;
  DesignRequirements requirements;
  DesignSearch search;
  std::string vehicle_file;  // set by UseVehicle ("" = each scenario's own)
};

// Loads and checks a spec; `data_dir` supplies the default base scenario. Throws InputError
// naming the spec file (or the file it refers to) and the key path.
DesignSpec LoadDesignSpec(const std::string& path, const std::string& data_dir);

// Replaces the nominal vehicle of every scenario and of the standard tests' base (plant factors
// still apply).
void UseVehicle(DesignSpec* spec, const VehicleParamsd& vehicle, const std::string& vehicle_file);

}  // namespace yawlab
