#include "tuning/standards_evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "model/units.h"
#include "validation/report_cells.h"
#include "validation/result_codec.h"
#include "validation/suite.h"

namespace yawlab {
namespace {

constexpr double kSpinDeg = 15.0;
constexpr double kRunViolationCap = 5.0;
constexpr double kSpeedScaleKmh = 5.0;
constexpr double kSearchSpeedStepKmh = 2.0;

Iso3888Part Part(const Iso3888Case& c) {
  return c.part == 1 ? Iso3888Part::kDoubleLaneChange : Iso3888Part::kObstacleAvoidance;
}

std::string CaseName(const Iso3888Case& c) {
  return "iso3888_" + std::to_string(c.part) + "_mu" + TrimmedFixed(c.mu, 2);
}

Scenario LaneBase(const Scenario& base, double mu) {
  Scenario b = base;
  b.friction = FrictionMap();
  b.friction.mu = mu;
  return b;
}

bool SwdPassed(const SwdRun& r) {
  return r.figures.pass && r.status == RunStatus::kCompleted &&
         r.metrics.peak_abs_beta_rad < kSpinDeg * kDegToRad;
}

// The run's normalised violation (standards_evaluation.h).
double SwdViolation(const SwdRun& r, const Fmvss126Config& c) {
  double g = -kRunViolationCap;
  const auto term = [&](double x) { g = std::max(g, std::isnan(x) ? 1.0 : x); };
  term((r.figures.ratio_1000 - c.ratio_1000_max) / c.ratio_1000_max);
  term((r.figures.ratio_1750 - c.ratio_1750_max) / c.ratio_1750_max);
  if (r.figures.displacement_applies) {
    term((c.displacement_min_m - r.figures.lateral_displacement_m) / c.displacement_min_m);
  }
  const double spin = kSpinDeg * kDegToRad;
  if (r.status != RunStatus::kCompleted || r.metrics.peak_abs_beta_rad >= spin) {
    g = std::max(g, 1.0 + std::max(0.0, r.metrics.peak_abs_beta_rad - spin) / spin);
  }
  if (!SwdPassed(r) && g <= 0.0) g = 0.5;  // failed for a reason the terms above do not see
  return std::min(g, kRunViolationCap);
}

// `r` with its margin and verdict, added to `out`; `lower_limit`: the value must reach the limit.
void AddRequirement(RequirementResult r, bool lower_limit, std::vector<RequirementResult>* out) {
  r.margin = lower_limit ? r.value - r.limit : r.limit - r.value;
  if (!(r.margin >= 0.0) && !std::isfinite(r.constraint)) r.constraint = 1.0;
  r.met = r.margin >= 0.0 && r.constraint <= 0.0;
  out->push_back(r);
}

// FMVSS 126 compliance: every run passes; the constraint is the worst run's violation.
RequirementResult FmvssRequirement(const StandardsFigures& f, const Fmvss126Config& fmvss) {
  RequirementResult r;
  r.name = "fmvss126_compliant";
  r.unit = "failed runs";
  r.limit = 0.0;
  int failed = 0;
  double worst = -kRunViolationCap;
  size_t worst_i = 0;
  for (size_t i = 0; i < f.swd.size(); ++i) {
    if (!SwdPassed(f.swd[i])) ++failed;
    const double g = SwdViolation(f.swd[i], fmvss);
    if (g > worst) {
      worst = g;
      worst_i = i;
    }
  }
  r.value = failed;
  r.constraint = worst;
  if (f.swd.empty()) {
    r.constraint = 1.0;
    r.value = 1.0;
    r.detail = f.full ? "A could not be determined (slowly increasing steer)" : "no runs";
  } else {
    const SwdRun& w = f.swd[worst_i];
    r.detail = std::to_string(f.swd.size() - failed) + " of " + std::to_string(f.swd.size()) +
               " runs pass" + (f.full ? "" : " (critical runs only)") + "; worst " +
               FixedOrDash(w.multiple, 2) + "A = " + FixedOrDash(w.amplitude_deg, 1) + " deg " +
               (w.direction < 0 ? "left" : "right") + ": ratio COS+1 s " +
               FixedOrDash(100.0 * w.figures.ratio_1000, 1) + " %, COS+1.75 s " +
               FixedOrDash(100.0 * w.figures.ratio_1750, 1) + " %, peak |beta| " +
               FixedOrDash(w.metrics.peak_abs_beta_rad * kRadToDeg, 1) + " deg";
    if (f.full) r.detail += ", A = " + FixedOrDash(f.a_deg, 1) + " deg";
  }
  return r;
}

double LaneRunViolation(const LaneChangeRun& r) {
  if (r.passed) return 0.0;
  if (!r.cones.reached_end || r.status != RunStatus::kCompleted) return 1.0;
  return 0.2 + 0.8 * std::min(1.0, r.cones.max_excess_m / 0.5);
}

}  // namespace

bool StandardsFigures::all_met() const {
  for (const RequirementResult& r : requirements) {
    if (!r.met) return false;
  }
  return true;
}

nlohmann::json RequirementsJson(const std::vector<RequirementResult>& requirements) {
  nlohmann::json j = nlohmann::json::array();
  for (const RequirementResult& r : requirements) {
    const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
    j.push_back({{"name", r.name},
                 {"unit", r.unit},
                 {"value", num(r.value)},
                 {"limit", num(r.limit)},
                 {"margin", num(r.margin)},
                 {"met", r.met},
                 {"detail", r.detail}});
  }
  return j;
}

std::string RequirementsText(const std::vector<RequirementResult>& requirements) {
  std::string out;
  for (const RequirementResult& r : requirements) {
    out += fmt::format("  {:<6} {:<34} value {:>10}  limit {:>10}  margin {:>10} {}{}{}\n",
                       r.met ? "met" : "FAILED", r.name, FixedOrDash(r.value, 4),
                       FixedOrDash(r.limit, 4), FixedOrDash(r.margin, 4), r.unit,
                       r.detail.empty() ? "" : "  ", r.detail);
  }
  return out;
}

StandardsEvaluator::StandardsEvaluator(const DesignSpec& spec, int jobs)
    : spec_(spec),
      jobs_(std::max(1, jobs)),
      cost_(spec.scenarios, spec.uncertainty, spec.weights, 1) {
  fmvss_.max_amplitude_deg = spec.fmvss126_max_amplitude_deg;
  lane_.UseDriver(spec.iso3888_driver);
}

size_t StandardsEvaluator::RequirementCount() const {
  const DesignRequirements& q = spec_.requirements;
  return (q.fmvss126_compliant ? 1 : 0) + (q.has_iso3888_margin ? spec_.iso3888.size() : 0) +
         q.no_spin.size() + (q.has_max_wheel_lock ? 1 : 0) + q.peak_beta_rad.size() +
         q.peak_beta_rad_nominal_plant.size() + q.yaw_rate_rms_radps_nominal_plant.size() +
         q.peak_beta_rad_as_shipped.size() + q.yaw_rate_rms_radps_as_shipped.size() +
         (q.has_iso7401_gain_floor ? 1 : 0) + (q.has_iso4138_max_ay_floor ? 1 : 0);
}

void StandardsEvaluator::ComputeUncontrolled() {
  if (uncontrolled_.ready) return;
  const ControllerSpec none = LoadControllerSpec("none");
  const size_t n_lane = spec_.iso3888.size();
  std::vector<SpeedSearch> lane(n_lane);
  Iso4138Result ramp;
  std::vector<ParallelJob> jobs;
  for (size_t i = 0; i < n_lane; ++i) {
    jobs.push_back(MakeJob(
        [&, i]() {
          lane[i] = SearchHighestPassedSpeed(LaneBase(spec_.base, spec_.iso3888[i].mu), none,
                                             Part(spec_.iso3888[i]), lane_);
        },
        [&lane, i](auto& io) { io(lane[i]); }));
  }
  double max_steer_deg = NAN;
  if (spec_.iso7401 || spec_.iso4138) {
    jobs.push_back(MakeJob(
        [&]() {
          const SisRun left = RunSlowlyIncreasingSteer(spec_.base, none, -1, fmvss_);
          const SisRun right = RunSlowlyIncreasingSteer(spec_.base, none, 1, fmvss_);
          const Iso4138Config r = RampToTwiceA(Iso4138Config(), CombineA(left, right, nullptr));
          max_steer_deg = r.max_steer_deg;
          ramp = RunSteadyStateRamp(spec_.base, none, iso7401_.direction, r,
                                    iso7401_.target_ay_mps2, false);
        },
        [&ramp, &max_steer_deg](auto& io) {
          io(ramp);
          io(max_steer_deg);
        }));
  }
  RunJobs(jobs_, jobs);
  for (const SpeedSearch& s : lane) uncontrolled_.iso3888_kmh.push_back(s.highest_passed_kmh);
  uncontrolled_.iso4138_max_steer_deg = max_steer_deg;
  uncontrolled_.iso4138_max_ay_mps2 = ramp.max_ay_mps2;
  if (spec_.iso4138 && !(ramp.ok && ramp.max_ay_mps2 > 0.0)) {
    throw std::runtime_error("ISO 4138: the uncontrolled car's ramp on " + spec_.base.name +
                             " gave no lateral acceleration" +
                             (ramp.error.empty() ? "" : " (" + ramp.error + ")"));
  }
  if (spec_.iso7401) {
    if (!std::isfinite(ramp.steer_at_target_ay_deg)) {
      throw std::runtime_error("ISO 7401: the uncontrolled car's ISO 4138 ramp on " +
                               spec_.base.name + " never reached the target ay");
    }
    const Iso7401Result step =
        RunStepSteerAtTargetAy(spec_.base, none, ramp.steer_at_target_ay_deg, iso7401_, false);
    uncontrolled_.iso7401_gain = step.yaw_rate.gain;
    uncontrolled_.iso7401_amplitude_deg = step.amplitude_deg;
  }
  uncontrolled_.ready = true;
}

void StandardsEvaluator::Prepare(const ControllerSpec& start) { ComputeUncontrolled(); }

void StandardsEvaluator::AddSteerTestsAndCases(const ControllerSpec& spec, StandardsFigures* f,
                                               std::vector<CostFunction::CaseResult>* cases,
                                               std::vector<ParallelJob>* jobs) const {
  if (spec_.iso4138) {
    jobs->push_back(MakeJob(
        [this, &spec, f]() {
          Iso4138Config r;
          r.max_steer_deg = uncontrolled_.iso4138_max_steer_deg;
          f->iso4138 = RunSteadyStateRamp(spec_.base, spec, iso7401_.direction, r,
                                          iso7401_.target_ay_mps2, false);
        },
        [f](auto& io) { io(f->iso4138); }));
  }
  if (spec_.iso7401) {
    jobs->push_back(MakeJob(
        [this, &spec, f]() {
          f->iso7401 = RunStepSteerAtTargetAy(spec_.base, spec, uncontrolled_.iso7401_amplitude_deg,
                                              iso7401_, false);
        },
        [f](auto& io) { io(f->iso7401); }));
  }
  for (size_t i = 0; i < cases->size(); ++i) {
    jobs->push_back(MakeJob([this, &spec, cases, i]() { (*cases)[i] = cost_.RunCase(spec, i); },
                            [cases, i](auto& io) { io((*cases)[i]); }));
  }
}

StandardsFigures StandardsEvaluator::EvaluateFull(const ControllerSpec& spec) {
  ComputeUncontrolled();
  StandardsFigures f;
  f.full = true;
  const size_t n_cases = static_cast<size_t>(cost_.runs_per_evaluation());
  const size_t n_lane = spec_.iso3888.size();
  std::vector<CostFunction::CaseResult> cases(n_cases);
  std::vector<SpeedSearch> lane(n_lane);
  SisRun sis[2];
  // Stage 1: the long jobs first (speed searches, SIS, ISO 7401), then the scenario runs.
  std::vector<ParallelJob> jobs;
  for (size_t i = 0; i < n_lane; ++i) {
    jobs.push_back(MakeJob(
        [&, i]() {
          lane[i] = SearchHighestPassedSpeed(LaneBase(spec_.base, spec_.iso3888[i].mu), spec,
                                             Part(spec_.iso3888[i]), lane_);
        },
        [&lane, i](auto& io) { io(lane[i]); }));
  }
  if (spec_.fmvss126) {
    for (int k = 0; k < 2; ++k) {
      jobs.push_back(MakeJob(
          [&, k]() {
            sis[k] = RunSlowlyIncreasingSteer(spec_.base, spec, k == 0 ? -1 : 1, fmvss_);
          },
          [&sis, k](auto& io) { io(sis[k]); }));
    }
  }
  AddSteerTestsAndCases(spec, &f, &cases, &jobs);
  RunJobs(jobs_, jobs);
  f.cost = cost_.Sum(cases);
  for (const SpeedSearch& s : lane) f.iso3888_kmh.push_back(s.highest_passed_kmh);
  // Stage 2: the sine-with-dwell series at this controller's A.
  if (spec_.fmvss126) {
    f.a_deg = CombineA(sis[0], sis[1], nullptr);
    struct Job {
      SwdAmplitude amplitude;
      int direction;
    };
    std::vector<Job> swd;
    for (const SwdAmplitude& a : SwdAmplitudes(f.a_deg, fmvss_)) {
      for (int direction : {-1, 1}) swd.push_back({a, direction});
    }
    f.swd.resize(swd.size());
    ParallelMap(jobs_, &f.swd, [&](size_t i) {
      return RunSineWithDwell(spec_.base, spec, swd[i].amplitude.multiple,
                              swd[i].amplitude.amplitude_deg, swd[i].direction, fmvss_, false);
    });
  }
  Requirements(&f);
  return f;
}

double StandardsEvaluator::Iso3888FloorKmh() const {
  return lane_.min_speed_kmh - lane_.resolution_kmh;
}

double StandardsEvaluator::Iso3888LimitKmh(size_t k) const {
  const double u = uncontrolled_.iso3888_kmh[k];
  const double margin = spec_.requirements.Iso3888MarginKmh(spec_.iso3888[k].part);
  return std::min((std::isfinite(u) ? u : Iso3888FloorKmh()) + margin, lane_.max_speed_kmh);
}

StandardsFigures StandardsEvaluator::EvaluateSearch(const ControllerSpec& spec) {
  ComputeUncontrolled();
  StandardsFigures f;
  const size_t n_cases = static_cast<size_t>(cost_.runs_per_evaluation());
  const size_t n_lane = spec_.iso3888.size();
  const bool lane_needed = spec_.requirements.has_iso3888_margin;
  std::vector<CostFunction::CaseResult> cases(n_cases);
  std::vector<LaneChangeRun> lane(lane_needed ? 2 * n_lane : 0);
  const bool swd_needed = spec_.fmvss126 && (spec_.requirements.fmvss126_compliant ||
                                             spec_.requirements.has_max_wheel_lock);
  f.swd.resize(swd_needed ? critical_.size() : 0);
  std::vector<ParallelJob> jobs;
  for (size_t i = 0; i < lane.size(); ++i) {
    jobs.push_back(MakeJob(
        [&, i]() {
          const Iso3888Case& c = spec_.iso3888[i / 2];
          const double limit = Iso3888LimitKmh(i / 2);
          if (limit <= Iso3888FloorKmh()) {  // met whatever the car does: nothing to run
            lane[i].passed = true;
            return;
          }
          const double speed = limit + (i % 2 == 0 ? 0.0 : kSearchSpeedStepKmh);
          lane[i] = RunLaneChange(LaneBase(spec_.base, c.mu), spec, Part(c), speed, lane_, false);
        },
        [&lane, i](auto& io) { io(lane[i]); }));
  }
  for (size_t i = 0; i < f.swd.size(); ++i) {
    jobs.push_back(MakeJob(
        [&, i]() {
          f.swd[i] =
              RunSineWithDwell(spec_.base, spec, critical_[i].multiple, critical_[i].amplitude_deg,
                               critical_direction_[i], fmvss_, false);
        },
        [&f, i](auto& io) { io(f.swd[i]); }));
  }
  AddSteerTestsAndCases(spec, &f, &cases, &jobs);
  RunJobs(jobs_, jobs);
  f.cost = cost_.Sum(cases);
  for (size_t k = 0; k < n_lane && lane_needed; ++k) {
    const LaneChangeRun& at = lane[2 * k];
    const LaneChangeRun& above = lane[2 * k + 1];
    f.iso3888_search.push_back(at.passed && above.passed ? -0.4 : LaneRunViolation(at));
  }
  Requirements(&f);
  return f;
}

void StandardsEvaluator::Requirements(StandardsFigures* f) const {
  const DesignRequirements& q = spec_.requirements;
  std::vector<RequirementResult>* out = &f->requirements;
  if (q.fmvss126_compliant) AddRequirement(FmvssRequirement(*f, fmvss_), false, out);
  if (q.has_iso3888_margin) Iso3888Requirements(*f, out);
  ScenarioRequirements(*f, out);
  if (q.has_iso7401_gain_floor) AddRequirement(Iso7401Requirement(*f), true, out);
  if (q.has_iso4138_max_ay_floor) AddRequirement(Iso4138Requirement(*f), true, out);
}

void StandardsEvaluator::Iso3888Requirements(const StandardsFigures& f,
                                             std::vector<RequirementResult>* out) const {
  const DesignRequirements& q = spec_.requirements;
  for (size_t k = 0; k < spec_.iso3888.size(); ++k) {
    RequirementResult r;
    r.name = CaseName(spec_.iso3888[k]) + "_entry_speed";
    r.unit = "km/h";
    const double u = uncontrolled_.iso3888_kmh[k];
    const double floor_kmh = Iso3888FloorKmh();
    const double margin = q.Iso3888MarginKmh(spec_.iso3888[k].part);
    r.limit = Iso3888LimitKmh(k);
    r.detail = "uncontrolled " + (std::isfinite(u) ? FixedOrDash(u, 0) : std::string("< 40")) +
               " km/h + " + FixedOrDash(margin, 1);
    if (f.full) {
      const double v = f.iso3888_kmh[k];
      r.value = std::isfinite(v) ? v : floor_kmh;
      r.constraint = (r.limit - r.value) / kSpeedScaleKmh;
      AddRequirement(r, true, out);
    } else {
      r.constraint = f.iso3888_search[k];
      r.value = r.constraint <= 0.0 ? r.limit : NAN;
      r.detail += r.constraint <= 0.0 ? "; passed at the limit" : "; failed at the limit";
      AddRequirement(r, true, out);
    }
  }
}

void StandardsEvaluator::ScenarioRequirements(const StandardsFigures& f,
                                              std::vector<RequirementResult>* out) const {
  const DesignRequirements& q = spec_.requirements;
  const UncertaintySet& set = spec_.uncertainty;
  const size_t n_corners = std::max<size_t>(1, set.corners.size());
  // The nominal plant's corner (none such: n_corners, every corner), and the corner that is the
  // scenario as shipped: without corners the one run of each scenario (the spec loader refuses an
  // `_as_shipped` requirement on a set of corners without one).
  const size_t nominal = set.NominalCorner() < set.corners.size() ? set.NominalCorner() : n_corners;
  const size_t as_shipped = set.corners.empty() ? 0 : set.AsShippedCorner();
  // The largest per-run figure (scenario-major, corners inner) of scenario `name` on `corner`, or
  // on every corner when corner == n_corners.
  const auto scenario_max = [&](const std::string& name, const std::vector<double>& per_run,
                                size_t corner) {
    double value = 0.0;
    for (size_t s = 0; s < spec_.scenarios.size(); ++s) {
      if (spec_.scenarios[s].name != name) continue;
      for (size_t c = 0; c < n_corners; ++c) {
        const size_t i = s * n_corners + c;
        if (i < per_run.size() && (corner == n_corners || c == corner)) {
          value = std::max(value, per_run[i]);
        }
      }
    }
    return value;
  };
  const auto scenario_index = [&](const std::string& name) {
    size_t index = 0;
    for (size_t s = 0; s < spec_.scenarios.size(); ++s) {
      if (spec_.scenarios[s].name == name) index = s;
    }
    return index;
  };
  for (const std::string& name : q.no_spin) {
    RequirementResult r;
    r.name = "no_spin." + name;
    r.unit = "deg";
    r.value = scenario_max(name, f.cost.peak_beta_rad, n_corners) * kRadToDeg;
    r.limit = spec_.scenarios[scenario_index(name)].spin_beta_deg;
    r.constraint = (r.value - r.limit) / r.limit;
    r.detail = "max peak |beta| over " + std::to_string(n_corners) + " corner(s)";
    if (r.value >= r.limit) r.constraint = std::max(r.constraint, 1e-9);  // reaching it spins
    AddRequirement(r, false, out);
  }
  if (q.has_max_wheel_lock) {
    RequirementResult r;
    r.name = "max_wheel_lock_s";
    r.unit = "s";
    r.limit = q.max_wheel_lock_s;
    r.value = f.cost.max_wheel_lock_s;
    for (const SwdRun& w : f.swd) r.value = std::max(r.value, w.metrics.longest_wheel_lock_s);
    r.constraint = (r.value - r.limit) / r.limit;
    r.detail = "scenario runs and sine-with-dwell runs";
    AddRequirement(r, false, out);
  }
  for (const auto& [name, limit] : q.peak_beta_rad) {
    RequirementResult r;
    r.name = "peak_beta_rad." + name;
    r.unit = "rad";
    r.value = scenario_max(name, f.cost.peak_beta_rad, n_corners);
    r.limit = limit;
    r.constraint = (r.value - r.limit) / r.limit;
    r.detail = "max over " + std::to_string(n_corners) + " corner(s)";
    AddRequirement(r, false, out);
  }
  const std::string nominal_detail =
      nominal < n_corners ? "the nominal plant (the corner without factors or offset)"
                          : "no plain corner: max over " + std::to_string(n_corners) + " corner(s)";
  const std::string shipped_detail =
      as_shipped < set.corners.size()
          ? "the scenario as shipped (corner '" + set.corners[as_shipped].name + "')"
          : std::string("the scenario as shipped (no uncertainty set)");
  struct OneCornerLimit {
    const char* prefix;
    const char* unit;
    const std::vector<std::pair<std::string, double>>& limits;
    const std::vector<double>& per_run;
    size_t corner;
    const std::string& detail;
  };
  for (const OneCornerLimit& l :
       {OneCornerLimit{"peak_beta_rad_nominal_plant.", "rad", q.peak_beta_rad_nominal_plant,
                       f.cost.peak_beta_rad, nominal, nominal_detail},
        OneCornerLimit{"yaw_rate_rms_radps_nominal_plant.", "rad/s",
                       q.yaw_rate_rms_radps_nominal_plant, f.cost.yaw_rate_rms_error_radps, nominal,
                       nominal_detail},
        OneCornerLimit{"peak_beta_rad_as_shipped.", "rad", q.peak_beta_rad_as_shipped,
                       f.cost.peak_beta_rad, as_shipped, shipped_detail},
        OneCornerLimit{"yaw_rate_rms_radps_as_shipped.", "rad/s", q.yaw_rate_rms_radps_as_shipped,
                       f.cost.yaw_rate_rms_error_radps, as_shipped, shipped_detail}}) {
    for (const auto& [name, limit] : l.limits) {
      RequirementResult r;
      r.name = l.prefix + name;
      r.unit = l.unit;
      r.value = scenario_max(name, l.per_run, l.corner);
      r.limit = limit;
      r.constraint = (r.value - r.limit) / r.limit;
      r.detail = l.detail;
      AddRequirement(r, false, out);
    }
  }
}

RequirementResult StandardsEvaluator::Iso7401Requirement(const StandardsFigures& f) const {
  const DesignRequirements& q = spec_.requirements;
  RequirementResult r;
  r.name = "iso7401_yaw_gain";
  r.limit = q.iso7401_yaw_gain_floor;
  const double g = f.iso7401.yaw_rate.ok ? f.iso7401.yaw_rate.gain : NAN;
  const VehicleParamsd& v = spec_.base.vehicle;
  const double neutral =
      iso7401_.speed_kmh / 3.6 / (v.wheelbase_m() * v.steering_ratio);  // (deg/s)/deg
  const double of = q.iso7401_gain_of_neutral_steer ? neutral : uncontrolled_.iso7401_gain;
  r.unit = q.iso7401_gain_of_neutral_steer ? "of neutral steer" : "of uncontrolled";
  r.value = g / of;
  r.constraint = std::isfinite(r.value) ? (r.limit - r.value) / r.limit : 1.0;
  r.detail = "gain " + FixedOrDash(g, 4) + " 1/s, uncontrolled " +
             FixedOrDash(uncontrolled_.iso7401_gain, 4) + " 1/s, neutral steer " +
             FixedOrDash(neutral, 4) + " 1/s";
  return r;
}

RequirementResult StandardsEvaluator::Iso4138Requirement(const StandardsFigures& f) const {
  RequirementResult r;
  r.name = "iso4138_max_ay";
  r.unit = "of uncontrolled";
  r.limit = spec_.requirements.iso4138_max_ay_floor;
  const double ay = f.iso4138.ok ? f.iso4138.max_ay_mps2 : NAN;
  r.value = ay / uncontrolled_.iso4138_max_ay_mps2;
  r.constraint = std::isfinite(r.value) ? (r.limit - r.value) / r.limit : 1.0;
  r.detail = "largest |ay| " + FixedOrDash(ay, 3) + " m/s^2, uncontrolled " +
             FixedOrDash(uncontrolled_.iso4138_max_ay_mps2, 3) + " m/s^2 (ramp to " +
             FixedOrDash(uncontrolled_.iso4138_max_steer_deg, 1) + " deg)";
  return r;
}

TunePoint StandardsEvaluator::ToPoint(const StandardsFigures& f) const {
  TunePoint p;
  p.terms = f.cost;
  p.objective = f.cost.total;
  p.valid = f.cost.diverged_runs == 0;
  for (const RequirementResult& r : f.requirements) p.constraints.push_back(r.constraint);
  if (f.full) {
    p.report["requirements"] = RequirementsJson(f.requirements);
    p.report["all_requirements_met"] = f.all_met();
    if (spec_.fmvss126) {
      p.report["fmvss126"] = {{"a_deg", std::isfinite(f.a_deg) ? nlohmann::json(f.a_deg) : nullptr},
                              {"runs", f.swd.size()}};
    }
  }
  return p;
}

void StandardsEvaluator::UpdateCritical(const StandardsFigures& full) {
  std::vector<size_t> order(full.swd.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<double> g;
  for (const SwdRun& r : full.swd) g.push_back(SwdViolation(r, fmvss_));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return g[a] > g[b]; });
  const size_t k = static_cast<size_t>(spec_.search.fmvss126_critical_runs);
  std::vector<SwdAmplitude> amps;
  std::vector<int> dirs;
  for (size_t i = 0; i < order.size() && amps.size() < k; ++i) {
    const SwdRun& r = full.swd[order[i]];
    amps.push_back({r.multiple, r.amplitude_deg});
    dirs.push_back(r.direction);
  }
  for (size_t i = 0; i < critical_.size() && amps.size() < 2 * k; ++i) {
    bool seen = false;
    for (size_t j = 0; j < amps.size(); ++j) {
      seen = seen || (std::abs(amps[j].multiple - critical_[i].multiple) < 1e-9 &&
                      dirs[j] == critical_direction_[i]);
    }
    if (!seen) {
      amps.push_back(critical_[i]);
      dirs.push_back(critical_direction_[i]);
    }
  }
  bool same = amps.size() == critical_.size();
  for (size_t i = 0; same && i < amps.size(); ++i) {
    same = amps[i].amplitude_deg == critical_[i].amplitude_deg &&
           amps[i].multiple == critical_[i].multiple && dirs[i] == critical_direction_[i];
  }
  if (!same) {
    critical_ = amps;
    critical_direction_ = dirs;
    search_changed_ = true;
  }
}

bool StandardsEvaluator::TakeSearchChanged() {
  const bool changed = search_changed_;
  search_changed_ = false;
  return changed;
}

TunePoint StandardsEvaluator::Evaluate(const ControllerSpec& spec) {
  return ToPoint(EvaluateSearch(spec));
}

TunePoint StandardsEvaluator::Verify(const ControllerSpec& spec, const TunePoint& searched) {
  ++verifications_;
  const StandardsFigures f = EvaluateFull(spec);
  UpdateCritical(f);
  return ToPoint(f);
}

void StandardsEvaluator::AddProvenance(nlohmann::json* provenance) const {
  nlohmann::json& p = *provenance;
  p["design_spec"] = {{"name", spec_.name}, {"file", spec_.file}};
  if (!spec_.vehicle_file.empty()) p["vehicle"] = spec_.vehicle_file;
  for (const Scenario& s : spec_.scenarios) {
    p["scenarios"].push_back({{"name", s.name}, {"file", s.source_file}});
  }
  p["uncertainty"]["name"] = spec_.uncertainty.name;
  p["uncertainty"]["file"] = spec_.uncertainty.file;
  for (const UncertaintyCorner& c : spec_.uncertainty.corners) {
    p["uncertainty"]["corners"].push_back(c.name);
  }
  const CostWeights& w = spec_.weights;
  p["weights"] = {{"yaw_rate_rms", w.yaw_rate_rms}, {"sideslip_violation", w.sideslip_violation},
                  {"brake_effort", w.brake_effort}, {"afs_effort", w.afs_effort},
                  {"chattering", w.chattering},     {"speed_loss", w.speed_loss}};
  nlohmann::json tests;
  tests["base_scenario"] = spec_.base.source_file;
  if (spec_.fmvss126) tests["fmvss126"] = {{"max_amplitude_deg", spec_.fmvss126_max_amplitude_deg}};
  for (size_t k = 0; k < spec_.iso3888.size(); ++k) {
    const double u = k < uncontrolled_.iso3888_kmh.size() ? uncontrolled_.iso3888_kmh[k] : NAN;
    tests["iso3888"].push_back(
        {{"part", spec_.iso3888[k].part},
         {"mu", spec_.iso3888[k].mu},
         {"uncontrolled_highest_passed_kmh", std::isfinite(u) ? nlohmann::json(u) : nullptr}});
  }
  if (!spec_.iso3888.empty()) tests["iso3888_driver"] = LaneChangeDriverName(spec_.iso3888_driver);
  if (spec_.iso7401) {
    tests["iso7401"] = {{"uncontrolled_yaw_gain_per_s", uncontrolled_.iso7401_gain},
                        {"uncontrolled_amplitude_deg", uncontrolled_.iso7401_amplitude_deg}};
  }
  if (spec_.iso4138) {
    tests["iso4138"] = {{"max_steer_deg", uncontrolled_.iso4138_max_steer_deg},
                        {"uncontrolled_max_ay_mps2", uncontrolled_.iso4138_max_ay_mps2}};
  }
  p["standard_tests"] = tests;
  p["fmvss126_critical_runs"] = spec_.search.fmvss126_critical_runs;
}

}  // namespace yawlab
