// One controller against a design spec's evaluation set (tuning/design_spec.h): the cost terms of
// the scenarios on every uncertainty corner, and each requirement with its value, limit, margin
// and a normalised constraint (<= 0 met), for `yawlab tune --spec` (docs/tuning-to-standards.md).
//
// Requirements, in this order (those the spec names):
//   fmvss126_compliant      value: failed SWD runs (limit 0). A run passes when
//                           Fmvss126Figures::pass, it completed and its peak |beta| < 15 deg.
//                           Constraint: the largest run violation, max of
//                           (ratio_1000 - 0.35) / 0.35, (ratio_1750 - 0.20) / 0.20,
//                           (1.83 m - displacement) / 1.83 m from 5A, and 1 + (peak |beta| -
//                           15 deg) / 15 deg for a spin or an unfinished run (NaN counts 1;
//                           each run capped at 5). No A (the SIS failed): 1.
//   iso3888_<part>_mu<mu>   value: highest entry speed passed (km/h; "< 40" counts as 39), limit:
//                           the uncontrolled car's + iso3888_margin_kmh (at most the search's
//                           maximum). Constraint (limit - value) / 5 km/h.
//   no_spin.<scenario>      value: max peak |beta| over the corners (deg), limit: the scenario's
//                           spin_beta_deg. Constraint (value - limit) / limit.
//   max_wheel_lock_s        value: longest lock of any scenario run and any SWD run evaluated.
//   peak_beta_rad.<scenario> value: max peak |beta| over the corners. (value - limit) / limit.
//   iso7401_yaw_gain        value: steady-state yaw-rate gain / the uncontrolled car's (or a
//                           neutral-steer car's, vx/(l*i_s), with iso7401_yaw_gain_of),
//                           limit: the floor. Constraint (limit - value) / limit; no steady
//                           state: 1.
// The objective is the scenario cost (tuning/cost.h); with no scenarios it is 0.
//
// The uncontrolled car's figures (ISO 3888 speeds, the ISO 7401 angle for 4 m/s^2 and its gain)
// are computed once, by Prepare, on the same base scenario (hence on the same vehicle).
// The ISO 7401 step steer of a controller starts from the uncontrolled car's angle and is rescaled
// to the target ay (RunStepSteerAtTargetAy).
//
// Two depths:
//   Full (Verify, EvaluateFull): the SIS both ways (A with the controller active), the whole SWD
//     series both ways, every ISO 3888 speed search, ISO 7401, every scenario on every corner.
//   Search (Evaluate): every scenario on every corner and ISO 7401 as in the full evaluation; of
//     FMVSS 126 only the critical runs: the fmvss126_critical_runs runs with the largest violation
//     in the latest full evaluation, joined by those of earlier ones (at most twice as many), at
//     the amplitudes of that evaluation (no SIS); of each ISO 3888 case one run at the limit speed
//     and one 2 km/h above: passing both gives -0.4, passing at the limit 0, failing at the limit
//     0.2 + 0.8 min(1, cone excess / 0.5 m) (1 when the car did not reach the end).
//   Tune verifies on the full set every candidate for the best point, so the best point and the
//   final verdict are always full evaluations.
// Every run of one evaluation goes on `jobs` threads and over the MPI ranks (RunJobs,
// tuning/parallel_map.h) into its own slot; results are combined in a fixed order, so the numbers
// are identical for any thread and rank count.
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
  std::vector<RequirementResult> requirements;
  bool all_met() const;
};

struct UncontrolledFigures {
  bool ready = false;
  std::vector<double> iso3888_kmh;  // NaN: even the lowest speed fails
  double iso7401_gain = NAN;
  double iso7401_amplitude_deg = NAN;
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
  // ISO 3888 case k: the entry speed to reach (the uncontrolled car's + the margin, at most the
  // search's maximum), and the figure of a car that passes no speed (the search's minimum less
  // one step): a limit at or below it is met by any car.
  double Iso3888LimitKmh(size_t k) const;
  double Iso3888FloorKmh() const;
  TunePoint ToPoint(const StandardsFigures& f) const;
  void UpdateCritical(const StandardsFigures& full);
  // The ISO 7401 step steer (when the spec has it) and every scenario case, as jobs of a batch.
  void AddIso7401AndCases(const ControllerSpec& spec, StandardsFigures* f,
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
