// Gain search with NLopt: `yawlab tune` (docs/tuning.md, "The gain search").
//
// Searches named numeric fields of a controller file (NumericFields paths, each with bounds and
// optionally log-scaled, mapped to the unit box) with a seeded global NLopt stage for
// global_share of the evaluations, then a local polish from the best point; each stage is chosen
// by its NLopt name. Constraints are NLopt inequality constraints (<= 0 met; through AUGLAG
// where the algorithm takes none): with a CostFunction no new spin, no wheel lock beyond
// max_wheel_lock_s, chi_low < chi_high and, when gain_bounds is given, K >= K_min per surface;
// with any other TuneEvaluator its own normalised requirements.
//
// The best point is tracked here, on verified numbers (the evaluator's full check), never taken
// from NLopt's return: a feasible point beats an infeasible one, then the lower objective wins
// (infeasible points of an evaluator that ranks by violation: fewer, then smaller violations).
// It is written atomically to out_file at every improvement, so Ctrl-C, the time budget or an
// exception inside the objective (caught, recorded in TuneResult::errors) always leave a
// complete file. The same inputs and seed give the same result for any thread or rank count.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "tuning/cost.h"

namespace yawlab {

struct TuneVariable {
  std::string path;  // as in NumericFields, e.g. "upper_layer.k1_radps"
  double lo, hi;
  bool log_scale;
};

// The default decision vector for a spec's type (bounds chosen as physical envelopes).
std::vector<TuneVariable> DefaultTuneVariables(const ControllerSpec& spec);

struct TuneOptions {
  std::string global_algorithm = "GN_ISRES";
  std::string local_algorithm = "LN_BOBYQA";  // "" for none
  int max_evaluations = 1000;
  double global_share = 0.7;
  double time_budget_s = 0.0;  // 0: none
  unsigned seed = 1;
  double max_beta_deg = 15.0;
  double max_wheel_lock_s = 0.3;
  std::vector<TuneVariable> variables;  // empty: DefaultTuneVariables
  std::string out_file;                 // written at every improvement and at the end
  bool progress = true;                 // to stderr
  std::string command_line;             // recorded in the provenance
  // Optional: the smallest gains the sliding conditions allow (verify), one per surface, for
  // constraints K >= K_min. Returns pairs (gain path, K_min).
  std::function<std::vector<std::pair<std::string, double>>(const ControllerSpec&)> gain_bounds;
};

// One evaluation as the search sees it.
struct TunePoint {
  double objective = 0.0;
  std::vector<double> constraints;  // normalised, <= 0 met; ConstraintCount() of them
  bool valid = true;                // false: infeasible whatever the constraints (a diverged run)
  CostTerms terms;                  // the cost's terms (for the report)
  nlohmann::json report;            // the evaluator's figures (e.g. requirements), provenance
  bool feasible() const;
  double violation() const;  // sum of the positive constraint values
  int violated() const;      // how many constraints are not met (an invalid point counts one more)
};

class TuneEvaluator {
 public:
  virtual ~TuneEvaluator() = default;
  // Once, before anything else, with the start point.
  virtual void Prepare(const ControllerSpec& start) {}
  virtual size_t ConstraintCount(const ControllerSpec& start) = 0;
  // The search's evaluation (may cover only the critical part of the problem).
  virtual TunePoint Evaluate(const ControllerSpec& spec) = 0;
  // The full check of a candidate for the best point (and of the start point); by default the
  // search evaluation is already the full one. May learn from it (e.g. which runs are critical).
  virtual TunePoint Verify(const ControllerSpec& spec, const TunePoint& searched) {
    return searched;
  }
  virtual bool RanksInfeasibleByViolation() const { return false; }
  // Whether the search evaluation changed since the last call (e.g. Verify found new critical
  // runs): the search then re-evaluates its search best, whose numbers are stale.
  virtual bool TakeSearchChanged() { return false; }
  // Appended to the stop reason when the best point is infeasible (", requirements not met"), so
  // that a search which ends on an infeasible point never reports a plain "converged".
  virtual std::string InfeasibleSuffix() const { return ""; }
  // What the provenance says about the problem (scenarios, weights, requirements, ...).
  virtual void AddProvenance(nlohmann::json* provenance) const {}
  // Number of evaluations that were full checks (for the report); 0 when Verify is the identity.
  virtual int verifications() const { return 0; }
};

struct TuneResult {
  ControllerSpec best;
  CostTerms start_cost;
  CostTerms best_cost;
  bool best_feasible = false;
  int evaluations = 0;
  double wall_time_s = 0.0;  // printed by the command, never written to the file (determinism)
  std::string stop_reason;   // "max evaluations", "time budget", "interrupted", ...
  std::vector<std::string> errors;    // exceptions caught inside the objective
  std::vector<std::string> warnings;  // e.g. an NLopt stage that failed (the best point is kept)
  nlohmann::json provenance;
  nlohmann::json start_report;  // TunePoint::report of the start point and of the best point
  nlohmann::json best_report;
};

// Runs the search from `start`. `stop` (may be null) is polled at every evaluation: set it from a
// signal handler to stop early.
TuneResult Tune(const ControllerSpec& start, const CostFunction& cost, const TuneOptions& options,
                const std::atomic<bool>* stop);

// The same search on any evaluator (the built-in constraints of TuneOptions are then not used:
// max_beta_deg, max_wheel_lock_s and gain_bounds belong to the CostFunction form above).
TuneResult Tune(const ControllerSpec& start, TuneEvaluator* evaluator, const TuneOptions& options,
                const std::atomic<bool>* stop);

// The spec with the decision vector `x` (in the variables' own units) applied.
ControllerSpec ApplyVariables(const ControllerSpec& spec, const std::vector<TuneVariable>& vars,
                              const std::vector<double>& x);

}  // namespace yawlab
