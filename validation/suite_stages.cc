#include "validation/suite_stages.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "tuning/parallel_map.h"
#include "validation/result_codec.h"

namespace yawlab {
namespace {

// FMVSS 126's slowly increasing steer (A), the ISO 4138 ramps up to 2A and the ISO 7401 step at
// the angle of the ramp in the step's direction that reached the target ay.
void RunSteerChain(const Scenario& base, const SuiteOptions& options, SuiteControllerResult* c) {
  c->fmvss126.sis[0] = RunSlowlyIncreasingSteer(base, c->spec, -1, options.fmvss126);
  c->fmvss126.sis[1] = RunSlowlyIncreasingSteer(base, c->spec, 1, options.fmvss126);
  c->fmvss126.a_deg = CombineA(c->fmvss126.sis[0], c->fmvss126.sis[1], &c->fmvss126.error);
  const Iso4138Config ramp = RampToTwiceA(options.iso4138, c->fmvss126.a_deg);
  c->iso4138[0] =
      RunSteadyStateRamp(base, c->spec, -1, ramp, options.iso7401.target_ay_mps2, false);
  c->iso4138[1] = RunSteadyStateRamp(base, c->spec, 1, ramp, options.iso7401.target_ay_mps2, true);
  const double amplitude = c->iso4138[options.iso7401.direction < 0 ? 0 : 1].steer_at_target_ay_deg;
  if (std::isfinite(amplitude)) {
    c->iso7401 = RunStepSteerAtTargetAy(base, c->spec, amplitude, options.iso7401, true);
  } else {
    c->iso7401.status = RunStatus::kCompleted;
    c->iso7401.message = "the ISO 4138 ramp never reached the target ay";
    c->iso7401.yaw_rate.error = c->iso7401.ay.error = c->iso7401.message;
  }
}

// ISO 3888 part `part` (0: -1, 1: -2) on the base's road with friction `mu`.
SpeedSearch RunLaneChangeSearch(const Scenario& base, const ControllerSpec& spec, size_t part,
                                double mu, const LaneChangeConfig& config) {
  Scenario b = base;
  b.friction = FrictionMap();
  b.friction.mu = mu;
  return SearchHighestPassedSpeed(
      b, spec, part == 0 ? Iso3888Part::kDoubleLaneChange : Iso3888Part::kObstacleAvoidance,
      config);
}

}  // namespace

SuiteInputs LoadSuiteInputs(const SuiteOptions& options) {
  const std::string& data = options.data_dir;
  SuiteInputs in;
  in.base_file = options.base_scenario.empty() ? data + "/scenarios/standard/base_80kmh_mu1.json"
                                               : options.base_scenario;
  in.base = LoadScenario(in.base_file);
  in.paper_files = options.paper_scenarios;
  if (in.paper_files.empty()) {
    for (const char* name : {"dlc_gravel", "jturn_slippery", "jturn_ice_entry"}) {
      in.paper_files.push_back(data + "/scenarios/" + name + ".json");
    }
  }
  for (const std::string& f : in.paper_files) in.paper.push_back(LoadScenario(f));
  if (!options.vehicle_file.empty()) {
    const VehicleParamsd vehicle = LoadVehicle(options.vehicle_file);
    in.base = WithVehicle(in.base, vehicle, options.vehicle_file);
    for (Scenario& s : in.paper) s = WithVehicle(s, vehicle, options.vehicle_file);
  }
  in.specs = {LoadControllerSpec("none")};
  in.tested = LoadControllerSpec(options.controller, ProvenanceRead::kCheckOnly);
  if (in.tested.type != "none") in.specs.push_back(in.tested);
  return in;
}

std::vector<SuiteControllerResult> ControllerSlots(const SuiteInputs& inputs,
                                                   const SuiteOptions& options) {
  std::vector<SuiteControllerResult> slots;
  std::set<std::string> used;
  for (const ControllerSpec& spec : inputs.specs) {
    SuiteControllerResult c;
    c.spec = spec;
    c.label = spec.name;
    for (int k = 2; used.count(c.label); ++k) c.label = spec.name + "_" + std::to_string(k);
    used.insert(c.label);
    c.fmvss126.controller = c.label;
    c.fmvss126.config = options.fmvss126;
    c.lane_change.resize(2 * options.lane_change_mu.size());
    slots.push_back(std::move(c));
  }
  return slots;
}

// Each job says what it sets. The comparison writes its files itself: it stays job 0, which runs
// on the root rank.
void RunFirstStage(const SuiteInputs& inputs, const SuiteOptions& options, int jobs,
                   SuiteResult* result) {
  const size_t n_mu = options.lane_change_mu.size();
  std::vector<ParallelJob> stage;
  stage.push_back(MakeJob(
      [&]() {
        result->paper = RunComparison(inputs.paper, inputs.specs, options.out_dir + "/paper",
                                      options.plots, options.command_line);
      },
      [result](auto& io) { io(result->paper); }));
  for (SuiteControllerResult& slot : result->controllers) {
    SuiteControllerResult* const c = &slot;  // what its jobs set
    stage.push_back(MakeJob([c, &inputs, &options]() { RunSteerChain(inputs.base, options, c); },
                            [c](auto& io) {
                              io(c->fmvss126.sis[0]);
                              io(c->fmvss126.sis[1]);
                              io(c->fmvss126.a_deg);
                              io(c->fmvss126.error);
                              io(c->iso4138[0]);
                              io(c->iso4138[1]);
                              io(c->iso7401);
                            }));
    for (size_t part = 0; part < 2; ++part) {
      for (size_t mi = 0; mi < n_mu; ++mi) {
        SpeedSearch* const search = &c->lane_change[part * n_mu + mi];
        stage.push_back(MakeJob(
            [c, search, part, mi, &inputs, &options]() {
              *search = RunLaneChangeSearch(inputs.base, c->spec, part, options.lane_change_mu[mi],
                                            options.lane_change);
            },
            [search](auto& io) { io(*search); }));
      }
    }
  }
  RunJobs(jobs, stage);
}

void RunSineWithDwellStage(const Scenario& base, const SuiteOptions& options, int jobs,
                           SuiteResult* result) {
  struct SwdJob {
    size_t controller;
    SwdAmplitude amplitude;
    int direction;
    bool keep_trace;
  };
  std::vector<SwdJob> swd;
  for (size_t ci = 0; ci < result->controllers.size(); ++ci) {
    const std::vector<SwdAmplitude> amps =
        SwdAmplitudes(result->controllers[ci].fmvss126.a_deg, options.fmvss126);
    // Traces kept for the figures: the left runs at the amplitude nearest 5A and at the final one.
    size_t near5 = 0;
    for (size_t k = 0; k < amps.size(); ++k) {
      if (std::abs(amps[k].multiple - 5.0) < std::abs(amps[near5].multiple - 5.0)) near5 = k;
    }
    for (size_t k = 0; k < amps.size(); ++k) {
      for (int direction : {-1, 1}) {
        swd.push_back(
            {ci, amps[k], direction, direction < 0 && (k == near5 || k + 1 == amps.size())});
      }
    }
  }
  std::vector<SwdRun> swd_runs(swd.size());
  ParallelMap(jobs, &swd_runs, [&](size_t i) {
    const SwdJob& j = swd[i];
    return RunSineWithDwell(base, result->controllers[j.controller].spec, j.amplitude.multiple,
                            j.amplitude.amplitude_deg, j.direction, options.fmvss126, j.keep_trace);
  });
  for (size_t i = 0; i < swd.size(); ++i) {
    result->controllers[swd[i].controller].fmvss126.runs.push_back(std::move(swd_runs[i]));
  }
}

}  // namespace yawlab
