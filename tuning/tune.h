// Gain search with NLopt (TUNING.md section 2): `yawlab tune`.
//
// Decision vector: named numeric fields of the controller file (NumericFields), each with bounds
// and optionally log-scaled, mapped to a unit box so every algorithm sees [0, 1]^n. Default set
// for MSMC: K1, K2, K3, phi1, phi2, phi3 (log), chi_low, chi_high, the brake slip cap, the
// reference time constant (log); for MAC its adaptation and model-following gains.
// Stages: a global algorithm (GN_ISRES, GN_DIRECT_L, GN_CRS2_LM, G_MLSL_LDS, ...) for
// global_share of the evaluations, then a local polish (LN_BOBYQA, LN_COBYLA, LN_SBPLX, ...) from
// the best point, each selectable by NLopt name. Seeded (nlopt::srand), so a run is reproducible.
// Constraints, as NLopt inequality constraints where the algorithm takes them (GN_ISRES,
// LN_COBYLA) and through AUGLAG otherwise:
//   no new spin:   max over the runs that did not spin at the start point of peak |beta| -
//                  max_beta_deg <= 0 (a run the start already spins, like every controller's
//                  jturn_ice_entry, stays in the cost but cannot make the problem infeasible)
//   no wheel lock: max over runs of the longest lock - max_wheel_lock_s <= 0
//   ordering:      chi_low - chi_high + 0.01 <= 0
//   gain bounds:   K_min - K <= 0 per surface, when a gain-bound function is given (verify)
// The best point is tracked here, not taken from NLopt's return: the best *feasible* evaluation
// (constraints re-checked on our own numbers), written atomically to the output file at every
// improvement, so Ctrl-C, the time budget or an exception inside the objective (caught, recorded,
// turned into nlopt::forced_stop and reported) always leave a complete file with the best so far.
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
};

// Runs the search from `start`. `stop` (may be null) is polled at every evaluation: set it from a
// signal handler to stop early.
TuneResult Tune(const ControllerSpec& start, const CostFunction& cost, const TuneOptions& options,
                const std::atomic<bool>* stop);

// The spec with the decision vector `x` (in the variables' own units) applied.
ControllerSpec ApplyVariables(const ControllerSpec& spec, const std::vector<TuneVariable>& vars,
                              const std::vector<double>& x);

}  // namespace yawlab
