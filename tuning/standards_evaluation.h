// One controller against a design spec's evaluation set (tuning/design_spec.h), for
// `yawlab tune --spec`: the cost terms of the scenarios on every uncertainty corner (the
// objective, tuning/cost.h; 0 with no scenarios), and each requirement the spec names, in the
// order fmvss126_compliant, iso3888_<part>_mu<mu>, no_spin.<scenario>, max_wheel_lock_s,
// peak_beta_rad[_nominal_plant].<scenario>, yaw_rate_rms_radps_nominal_plant.<scenario>,
// peak_beta_rad_as_shipped.<scenario>, yaw_rate_rms_radps_as_shipped.<scenario>,
// iso7401_yaw_gain, iso4138_max_ay, with its value, limit, margin (its own unit, >= 0 met) and
// normalised constraint (<= 0 met). Definitions of every value, limit and constraint:
// docs/tuning-to-standards.md, "Requirements".
//
// Prepare computes the uncontrolled car's figures once, on the same base scenario (so on the
// same vehicle). Verify / EvaluateFull run everything (the SIS and the whole sine-with-dwell
// series both ways, every ISO 3888 speed search, ISO 7401, every scenario on every corner);
// Evaluate, the search's depth, runs only the critical sine-with-dwell runs and two speeds per
// ISO 3888 case (docs/tuning-to-standards.md). The runs go on `jobs` threads and MPI ranks
// (tuning/parallel_map.h) into fixed slots, so the numbers do not depend on either count.
#pragma once

#include <string>
#include <vector>

#include "tuning/design_spec.h"
#include "tuning/parallel_map.h"
#include "tuning/tune.h"
#include "validation/fmvss126.h"
#include "validation/iso3888.h"
#include "validation/iso7401.h"

namespace yawlab {

struct RequirementResult {
  std::string name;
  std::string unit;
  double value = 0.0;
  double limit = 0.0;
  double margin = 0.0;  // in the requirement's unit, >= 0 met
  bool met = false;
  double constraint = 0.0;  // normalised, <= 0 met
  std::string detail;
};

struct StandardsFigures {
  bool full = false;
  CostTerms cost;
  double a_deg = NAN;
  std::vector<SwdRun> swd;             // the runs evaluated (no traces)
  std::vector<double> iso3888_kmh;     // full: the highest entry speed passed per case
  std::vector<double> iso3888_search;  // search: the constraint value per case
  Iso7401Result iso7401;
  Iso4138Result iso4138;  // the ramp (no trace)
  std::vector<RequirementResult> requirements;
  bool all_met() const;
};

struct UncontrolledFigures {
  bool ready = false;
  std::vector<double> iso3888_kmh;  // NaN: even the lowest speed fails
  double iso7401_gain = NAN;
  double iso7401_amplitude_deg = NAN;
  double iso4138_max_steer_deg = NAN;  // where the ramp ends: twice the uncontrolled car's A
  double iso4138_max_ay_mps2 = NAN;
};

// Requirement results as JSON (for the provenance) and as text lines (for the command).
nlohmann::json RequirementsJson(const std::vector<RequirementResult>& requirements);
std::string RequirementsText(const std::vector<RequirementResult>& requirements);

class StandardsEvaluator : public TuneEvaluator {
 public:
  StandardsEvaluator(const DesignSpec& spec, int jobs);

  // The uncontrolled car's figures (once). The critical FMVSS runs come from the first Verify
  // (the start point's).
  void Prepare(const ControllerSpec& start) override;
  size_t ConstraintCount(const ControllerSpec& start) override { return RequirementCount(); }
  TunePoint Evaluate(const ControllerSpec& spec) override;
  TunePoint Verify(const ControllerSpec& spec, const TunePoint& searched) override;
  bool RanksInfeasibleByViolation() const override { return true; }
  void AddProvenance(nlohmann::json* provenance) const override;
  int verifications() const override { return verifications_; }
  std::string InfeasibleSuffix() const override { return ", requirements not met"; }

  void ComputeUncontrolled();
  const UncontrolledFigures& uncontrolled() const { return uncontrolled_; }
  StandardsFigures EvaluateFull(const ControllerSpec& spec);
  StandardsFigures EvaluateSearch(const ControllerSpec& spec);
  size_t RequirementCount() const;
  bool TakeSearchChanged() override;

 private:
  void Requirements(StandardsFigures* f) const;
  void Iso3888Requirements(const StandardsFigures& f, std::vector<RequirementResult>* out) const;
  void ScenarioRequirements(const StandardsFigures& f, std::vector<RequirementResult>* out) const;
  RequirementResult Iso7401Requirement(const StandardsFigures& f) const;
  RequirementResult Iso4138Requirement(const StandardsFigures& f) const;
  // ISO 3888 case k: the entry speed to reach (the uncontrolled car's + the margin, at most the
  // search's maximum), and the figure of a car that passes no speed (the search's minimum less
  // one step): a limit at or below it is met by any car.
  double Iso3888LimitKmh(size_t k) const;
  double Iso3888FloorKmh() const;
  TunePoint ToPoint(const StandardsFigures& f) const;
  void UpdateCritical(const StandardsFigures& full);
  // The ISO 7401 step steer and the ISO 4138 ramp (when the spec has them) and every scenario
  // case, as jobs of a batch.
  void AddSteerTestsAndCases(const ControllerSpec& spec, StandardsFigures* f,
                             std::vector<CostFunction::CaseResult>* cases,
                             std::vector<ParallelJob>* jobs) const;

  DesignSpec spec_;
  int jobs_;
  CostFunction cost_;
  Fmvss126Config fmvss_;
  LaneChangeConfig lane_;
  Iso7401Config iso7401_;
  UncontrolledFigures uncontrolled_;
  std::vector<SwdAmplitude> critical_;  // amplitude (multiple, deg) with the direction below
  std::vector<int> critical_direction_;
  bool search_changed_ = false;
  int verifications_ = 0;
};

}  // namespace yawlab
