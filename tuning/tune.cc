#include "tuning/tune.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlopt.hpp>
#include <stdexcept>

#include "model/io/atomic_file.h"
#include "model/io/errors.h"
#include "model/units.h"
#include "tuning/parallel_map.h"

namespace yawlab {
namespace {

using Clock = std::chrono::steady_clock;

double* FieldPointer(ControllerSpec* spec, const std::string& path) {
  for (SpecField& f : NumericFields(spec)) {
    if (path == f.path) return f.value;
  }
  return nullptr;
}

double ToUnit(const TuneVariable& v, double x) {
  x = std::clamp(x, v.lo, v.hi);
  return v.log_scale ? (std::log(x) - std::log(v.lo)) / (std::log(v.hi) - std::log(v.lo))
                     : (x - v.lo) / (v.hi - v.lo);
}
double FromUnit(const TuneVariable& v, double u) {
  u = std::clamp(u, 0.0, 1.0);
  return v.log_scale ? std::exp(std::log(v.lo) + u * (std::log(v.hi) - std::log(v.lo)))
                     : v.lo + u * (v.hi - v.lo);
}

nlohmann::json TermsJson(const CostTerms& c) {
  nlohmann::json j;
  j["total"] = c.total;
  c.VisitTerms([&](const char* name, double v) { j["terms"][name] = v; });
  j["max_peak_beta_rad"] = c.max_peak_beta_rad;
  j["max_wheel_lock_s"] = c.max_wheel_lock_s;
  j["spun_runs"] = c.spun_runs;
  j["diverged_runs"] = c.diverged_runs;
  j["runs"] = c.runs;
  return j;
}

nlohmann::json CostWeightsJson(const CostWeights& w) {
  return {{"yaw_rate_rms", w.yaw_rate_rms}, {"sideslip_violation", w.sideslip_violation},
          {"brake_effort", w.brake_effort}, {"afs_effort", w.afs_effort},
          {"chattering", w.chattering},     {"speed_loss", w.speed_loss}};
}

// Provenance paths are kept relative to where tune ran, so a committed file names no machine.
std::string RelativeToWorkingDirectory(const std::string& path) {
  char buf[4096];
  if (getcwd(buf, sizeof buf) == nullptr) return path;
  const std::string cwd = std::string(buf) + "/";
  return path.rfind(cwd, 0) == 0 ? path.substr(cwd.size()) : path;
}

bool TakesInequalityConstraints(nlopt::algorithm a) {
  return a == nlopt::GN_ISRES || a == nlopt::LN_COBYLA || a == nlopt::LD_MMA ||
         a == nlopt::LD_SLSQP || a == nlopt::GN_ORIG_DIRECT || a == nlopt::GN_ORIG_DIRECT_L ||
         a == nlopt::AUGLAG || a == nlopt::LD_CCSAQ;
}

nlopt::algorithm AlgorithmByName(const std::string& name) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  if (static_cast<int>(a) < 0) {
    throw InputError("unknown NLopt algorithm '" + name +
                     "' (e.g. GN_ISRES, GN_DIRECT_L, GN_CRS2_LM, G_MLSL_LDS, LN_BOBYQA, "
                     "LN_COBYLA, LN_SBPLX)");
  }
  const std::string full = nlopt_algorithm_name(a);
  if (name.rfind("LD_", 0) == 0 || name.rfind("GD_", 0) == 0) {
    throw InputError("NLopt algorithm '" + name + "' needs gradients, which a simulation cost " +
                     "does not have; use a derivative-free one (GN_*, LN_*)");
  }
  return static_cast<nlopt::algorithm>(a);
}

// The built-in evaluator: the cost with the spin, lock, ordering and gain-bound constraints.
class CostEvaluator : public TuneEvaluator {
 public:
  CostEvaluator(const CostFunction& cost, const TuneOptions& options)
      : cost_(cost), options_(options) {}

  void Prepare(const ControllerSpec& start) override {
    // The first look only learns which runs the start spins (exempt from the spin constraint).
    const CostTerms terms = cost_.Evaluate(start);
    for (double peak : terms.peak_beta_rad) {
      spun_at_start_.push_back(peak > options_.max_beta_deg * kDegToRad);
    }
  }

  size_t ConstraintCount(const ControllerSpec& start) override {
    return 3 + GainBounds(start).size();
  }

  TunePoint Evaluate(const ControllerSpec& spec) override {
    TunePoint p;
    p.terms = cost_.Evaluate(spec);
    p.objective = p.terms.total;
    p.valid = p.terms.diverged_runs == 0;
    double peak = 0.0;
    for (size_t i = 0; i < p.terms.peak_beta_rad.size(); ++i) {
      if (i >= spun_at_start_.size() || !spun_at_start_[i]) {
        peak = std::max(peak, p.terms.peak_beta_rad[i]);
      }
    }
    p.constraints.push_back(peak / (options_.max_beta_deg * kDegToRad) - 1.0);
    p.constraints.push_back((p.terms.max_wheel_lock_s - options_.max_wheel_lock_s) /
                            options_.max_wheel_lock_s);
    const CoordinationConfig& c =
        spec.type == "mac" ? spec.mac.coordination : spec.msmc.coordination;
    p.constraints.push_back(c.chi_low - c.chi_high + 0.01);
    ControllerSpec probe = spec;
    for (const auto& [path, k_min] : GainBounds(spec)) {
      const double* k = FieldPointer(&probe, path);
      p.constraints.push_back(k == nullptr || k_min <= 0 ? 0.0 : (k_min - *k) / k_min);
    }
    return p;
  }

  void AddProvenance(nlohmann::json* provenance) const override {
    nlohmann::json& p = *provenance;
    for (const Scenario& s : cost_.scenarios()) {
      p["scenarios"].push_back(
          {{"name", s.name}, {"file", RelativeToWorkingDirectory(s.source_file)}});
    }
    p["uncertainty"]["name"] = cost_.uncertainty().name;
    p["uncertainty"]["file"] = RelativeToWorkingDirectory(cost_.uncertainty().file);
    for (const UncertaintyCorner& c : cost_.uncertainty().corners) {
      p["uncertainty"]["corners"].push_back(c.name);
    }
    p["weights"] = CostWeightsJson(cost_.weights());
    p["constraints"] = {{"max_beta_deg", options_.max_beta_deg},
                        {"max_wheel_lock_s", options_.max_wheel_lock_s}};
  }

 private:
  std::vector<std::pair<std::string, double>> GainBounds(const ControllerSpec& spec) const {
    return options_.gain_bounds ? options_.gain_bounds(spec)
                                : std::vector<std::pair<std::string, double>>();
  }

  const CostFunction& cost_;
  const TuneOptions& options_;
  std::vector<bool> spun_at_start_;
};

// What NLopt sees for a decision vector that is no controller (ControllerSpecProblem).
constexpr double kInvalidObjective = 1e6;

// Whether `a` ranks before `b` (see tune.h).
bool Better(const TunePoint& a, const TunePoint& b, bool by_violation) {
  const bool fa = a.feasible(), fb = b.feasible();
  if (fa != fb) return fa;
  // Among infeasible points: fewer requirements failed first (one that cannot be met must not buy
  // its smaller shortfall with the others), then the smaller total violation.
  if (!fa && by_violation && a.violated() != b.violated()) return a.violated() < b.violated();
  if (!fa && by_violation && a.violation() != b.violation()) return a.violation() < b.violation();
  return a.objective < b.objective;
}

// One search: the cached evaluation, the constraints, the best feasible point, checkpoints.
class Search {
 public:
  Search(const ControllerSpec& start, TuneEvaluator* evaluator, const TuneOptions& options,
         const std::atomic<bool>* stop, TuneResult* result)
      : start_(start), evaluator_(evaluator), options_(options), stop_(stop), result_(result) {
    vars_ = options.variables.empty() ? DefaultTuneVariables(start) : options.variables;
    for (const TuneVariable& v : vars_) {
      ControllerSpec probe = start;
      if (FieldPointer(&probe, v.path) == nullptr) {
        throw InputError("tune variable '" + v.path + "' is not a numeric field of a '" +
                         start.type + "' controller");
      }
      if (!(v.lo < v.hi) || (v.log_scale && v.lo <= 0.0)) {
        throw InputError("tune variable '" + v.path +
                         "': bounds must be lo < hi (and > 0 when "
                         "log-scaled)");
      }
    }
    began_ = Clock::now();
  }

  const std::vector<TuneVariable>& vars() const { return vars_; }

  std::vector<double> StartUnit() const {
    ControllerSpec s = start_;
    std::vector<double> u;
    for (const TuneVariable& v : vars_) u.push_back(ToUnit(v, *FieldPointer(&s, v.path)));
    return u;
  }

  ControllerSpec SpecAt(const std::vector<double>& u) const {
    std::vector<double> x;
    for (size_t i = 0; i < vars_.size(); ++i) x.push_back(FromUnit(vars_[i], u[i]));
    return ApplyVariables(start_, vars_, x);
  }

  size_t ConstraintCount() {
    if (!have_constraint_count_) {
      constraint_count_ = evaluator_->ConstraintCount(start_);
      have_constraint_count_ = true;
    }
    return constraint_count_;
  }

  double Objective(const std::vector<double>& u) { return At(u).objective; }
  double Constraint(size_t k, const std::vector<double>& u) {
    const TunePoint& p = At(u);
    return k < p.constraints.size() ? p.constraints[k] : 0.0;
  }

  void set_budget(int evaluations) { budget_ = evaluations; }
  bool stopped() const { return stop_reason_.size() > 0; }
  const std::string& stop_reason() const { return stop_reason_; }

  // Evaluates and records the start point (the "before" of the report).
  void EvaluateStart() {
    evaluator_->Prepare(start_);
    ConstraintCount();
    const TunePoint& p = At(StartUnit(), /*count_against_budget=*/false);
    result_->start_cost = p.terms;
    result_->start_report = have_best_ ? best_.report : p.report;
  }

  void Finish() {
    result_->evaluations = evaluations_;
    result_->wall_time_s = Seconds();
    if (result_->stop_reason.empty()) result_->stop_reason = stop_reason_;
  }

  double Seconds() const { return std::chrono::duration<double>(Clock::now() - began_).count(); }

  void WriteCheckpoint() {
    if (options_.out_file.empty() || !have_best_ || !Ranks::root()) return;
    ControllerSpec out = result_->best;
    // The tuned file is named after itself and says where it came from.
    std::string stem = options_.out_file.substr(options_.out_file.find_last_of('/') + 1);
    if (stem.size() > 5 && stem.substr(stem.size() - 5) == ".json") stem.resize(stem.size() - 5);
    out.name = stem;
    out.description = "Tuned by yawlab tune from '" + start_.name + "' (" +
                      (start_.file.empty() ? std::string("built-in") : start_.file) +
                      "); the provenance block says how.";
    out.provenance = Provenance();
    WriteFileAtomic(options_.out_file, ControllerSpecToJson(out).dump(2) + "\n");
  }

  nlohmann::json Provenance() const {
    nlohmann::json p;
    p["tool"] = "yawlab tune";
    p["version"] = YAWLAB_VERSION;
    p["algorithm"] = options_.global_algorithm +
                     (options_.local_algorithm.empty() ? "" : "+" + options_.local_algorithm);
    p["seed"] = options_.seed;
    p["evaluations"] = evaluations_;
    p["max_evaluations"] = options_.max_evaluations;
    p["stop_reason"] = !result_->stop_reason.empty() ? result_->stop_reason
                       : stop_reason_.empty()        ? "running"
                                                     : stop_reason_;
    p["best_feasible"] = result_->best_feasible;
    evaluator_->AddProvenance(&p);
    if (evaluator_->verifications() > 0) p["verifications"] = evaluator_->verifications();
    for (const TuneVariable& v : vars_) {
      p["variables"].push_back(
          {{"path", v.path}, {"lo", v.lo}, {"hi", v.hi}, {"log_scale", v.log_scale}});
    }
    p["cost_before"] = TermsJson(result_->start_cost);
    p["cost_after"] = TermsJson(result_->best_cost);
    if (!result_->start_report.is_null()) p["before"] = result_->start_report;
    if (have_best_ && !best_.report.is_null()) p["after"] = best_.report;
    if (!options_.command_line.empty()) p["command"] = options_.command_line;
    if (!result_->errors.empty()) p["errors"] = result_->errors;
    if (!result_->warnings.empty()) p["warnings"] = result_->warnings;
    return p;
  }

 private:
  struct Cached {
    std::vector<double> u;
    TunePoint point;
  };

  const TunePoint& At(const std::vector<double>& u, bool count_against_budget = true) {
    if (have_last_ && u == last_.u) return last_.point;
    // Decided by every MPI rank together (each sees its own clock and signals), so that all
    // ranks stop at the same evaluation (tuning/parallel_map.h); one process: the flags as they
    // are.
    if (AnyRank(stop_ != nullptr && stop_->load())) Stop("interrupted");
    if (AnyRank(options_.time_budget_s > 0.0 && Seconds() >= options_.time_budget_s)) {
      Stop("time budget");
    }
    if (count_against_budget && stage_evaluations_ >= budget_) Stop("stage budget");
    const ControllerSpec spec = SpecAt(u);
    Cached c;
    c.u = u;
    bool better = false;
    if (const std::string problem = ControllerSpecProblem(spec); !problem.empty()) {
      // Not a controller at all (e.g. chi_low >= chi_high): never a candidate, never written.
      c.point.valid = false;
      c.point.objective = kInvalidObjective;
      c.point.constraints.assign(ConstraintCount(), 1.0);
      if (count_against_budget) {
        ++evaluations_;
        ++stage_evaluations_;
      }
      last_ = std::move(c);
      have_last_ = true;
      return last_.point;
    }
    try {
      c.point = evaluator_->Evaluate(spec);
      c.point.constraints.resize(ConstraintCount(), 0.0);
      const bool by_violation = evaluator_->RanksInfeasibleByViolation();
      if (!have_search_best_ || Better(c.point, search_best_, by_violation)) {
        // A candidate: checked on the whole problem, ranked against the best on verified numbers.
        // It becomes the search best (its search numbers are the ones to beat from now on).
        TunePoint verified = evaluator_->Verify(spec, c.point);
        verified.constraints.resize(ConstraintCount(), 0.0);
        search_best_ = c.point;
        have_search_best_ = true;
        if (evaluator_->TakeSearchChanged()) {
          search_best_ = evaluator_->Evaluate(spec);
          search_best_.constraints.resize(ConstraintCount(), 0.0);
        }
        if (!have_best_ || Better(verified, best_, by_violation)) {
          better = true;
          have_best_ = true;
          best_ = verified;
          result_->best = spec;
          result_->best_cost = verified.terms;
          result_->best_feasible = verified.feasible();
          result_->best_report = verified.report;
          WriteCheckpoint();
        }
      }
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (const std::exception& e) {
      result_->errors.push_back(e.what());
      Stop("error in the objective");
    }
    if (count_against_budget) {
      ++evaluations_;
      ++stage_evaluations_;
    }
    if (options_.progress && (better || Seconds() - last_print_s_ > 2.0)) {
      last_print_s_ = Seconds();
      const double per_eval = evaluations_ > 0 ? Seconds() / evaluations_ : 0.0;
      std::string violation;
      if (!result_->best_feasible && evaluator_->RanksInfeasibleByViolation()) {
        violation = fmt::format(" violation {:.3f}", best_.violation());
      }
      fmt::print(stderr,
                 "tune: eval {}/{}  cost {:.5f}  best {:.5f}{}{} (start {:.5f})  elapsed {:.1f} s  "
                 "remaining ~{:.0f} s\n",
                 evaluations_, options_.max_evaluations, c.point.objective, best_.objective,
                 result_->best_feasible ? "" : " (infeasible)", violation,
                 result_->start_cost.total, Seconds(),
                 per_eval * std::max(0, options_.max_evaluations - evaluations_));
    }
    last_ = std::move(c);
    have_last_ = true;
    return last_.point;
  }

  [[noreturn]] void Stop(const std::string& reason) {
    if (stop_reason_.empty() || reason != "stage budget") stop_reason_ = reason;
    throw nlopt::forced_stop();
  }

 public:
  void Warn(const std::string& message) { result_->warnings.push_back(message); }
  void ClearStageStop() {
    if (stop_reason_ == "stage budget") stop_reason_.clear();
    stage_evaluations_ = 0;
  }
  std::vector<double> BestUnit() const {
    ControllerSpec s = result_->best;
    std::vector<double> u;
    for (const TuneVariable& v : vars_) u.push_back(ToUnit(v, *FieldPointer(&s, v.path)));
    return u;
  }

 private:
  ControllerSpec start_;
  TuneEvaluator* evaluator_;
  const TuneOptions& options_;
  const std::atomic<bool>* stop_;
  TuneResult* result_;
  std::vector<TuneVariable> vars_;
  Clock::time_point began_;
  Cached last_;
  bool have_last_ = false;
  TunePoint best_, search_best_;
  bool have_best_ = false;
  bool have_search_best_ = false;
  int evaluations_ = 0;
  int stage_evaluations_ = 0;
  int budget_ = 0;
  size_t constraint_count_ = 0;
  bool have_constraint_count_ = false;
  double last_print_s_ = -10.0;
  std::string stop_reason_;
};

struct ConstraintData {
  Search* search;
  size_t index;
};

double ObjectiveThunk(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  return static_cast<Search*>(data)->Objective(u);
}
double ConstraintThunk(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  const auto* d = static_cast<const ConstraintData*>(data);
  return d->search->Constraint(d->index, u);
}

// One NLopt stage from u0 with `evaluations` evaluations. Returns false when the search must stop
// (interrupt, time budget, error).
bool RunStage(Search* search, const std::string& name, int evaluations, std::vector<double> u0,
              unsigned seed) {
  if (evaluations <= 0) return true;
  const nlopt::algorithm algorithm = AlgorithmByName(name);
  const unsigned n = static_cast<unsigned>(u0.size());
  nlopt::srand(seed);
  std::vector<ConstraintData> data;
  for (size_t k = 0; k < search->ConstraintCount(); ++k) data.push_back({search, k});
  const auto configure = [&](nlopt::opt* o) {
    o->set_lower_bounds(std::vector<double>(n, 0.0));
    o->set_upper_bounds(std::vector<double>(n, 1.0));
    o->set_maxeval(evaluations + 1);
  };
  nlopt::opt inner(algorithm, n);
  configure(&inner);
  if (algorithm == nlopt::G_MLSL_LDS || algorithm == nlopt::G_MLSL) {
    nlopt::opt local(nlopt::LN_BOBYQA, n);
    local.set_xtol_rel(1e-3);
    inner.set_local_optimizer(local);
  }
  if (algorithm == nlopt::LN_BOBYQA || algorithm == nlopt::LN_SBPLX ||
      algorithm == nlopt::LN_COBYLA || algorithm == nlopt::LN_NELDERMEAD) {
    inner.set_xtol_rel(1e-4);
    inner.set_initial_step(0.05);
  }
  nlopt::opt outer = TakesInequalityConstraints(algorithm) ? inner : nlopt::opt(nlopt::AUGLAG, n);
  if (!TakesInequalityConstraints(algorithm)) {
    configure(&outer);
    outer.set_local_optimizer(inner);
  }
  outer.set_min_objective(ObjectiveThunk, search);
  for (ConstraintData& d : data) outer.add_inequality_constraint(ConstraintThunk, &d, 0.0);
  search->set_budget(evaluations);
  double value = 0.0;
  try {
    outer.optimize(u0, value);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::runtime_error& e) {
    // NLopt's generic failure (e.g. a degenerate local stage): the best point is kept, and said.
    search->Warn("NLopt " + name + " stage failed (" + e.what() +
                 "); the best point so far is kept");
  }
  const bool must_stop = search->stopped() && search->stop_reason() != "stage budget";
  search->ClearStageStop();
  return !must_stop;
}

}  // namespace

std::vector<TuneVariable> DefaultTuneVariables(const ControllerSpec& spec) {
  if (spec.type == "mac") {
    return {{"adaptation.k_beta_per_s", 0.5, 50.0, true},
            {"adaptation.k_r_per_s", 1.0, 100.0, true},
            {"adaptation.gamma_front_per_rad2_s", 1e2, 1e6, true},
            {"adaptation.gamma_rear_per_rad2_s", 1e2, 1e6, true},
            {"phase_plane.chi_low", 0.0, 1.5, false},
            {"phase_plane.chi_high", 0.05, 2.0, false},
            {"slip_controller.max_brake_slip", 0.02, 0.3, false},
            {"reference_time_constant_s", 0.01, 0.3, true}};
  }
  return {{"upper_layer.k1_radps", 0.01, 10.0, true},
          {"upper_layer.k2_radps2", 0.1, 50.0, true},
          {"slip_controller.k3_per_s", 1.0, 500.0, true},
          {"upper_layer.phi1_rad", 1e-4, 0.1, true},
          {"upper_layer.phi2_radps", 1e-3, 0.3, true},
          {"slip_controller.phi3", 1e-3, 0.2, true},
          {"phase_plane.chi_low", 0.0, 1.5, false},
          {"phase_plane.chi_high", 0.05, 2.0, false},
          {"slip_controller.max_brake_slip", 0.02, 0.3, false},
          {"reference_time_constant_s", 0.01, 0.3, true}};
}

ControllerSpec ApplyVariables(const ControllerSpec& spec, const std::vector<TuneVariable>& vars,
                              const std::vector<double>& x) {
  ControllerSpec out = spec;
  for (size_t i = 0; i < vars.size(); ++i) {
    double* field = FieldPointer(&out, vars[i].path);
    if (field == nullptr) throw InputError("unknown tune variable '" + vars[i].path + "'");
    *field = x[i];
  }
  out.msmc.limits = out.limits;
  out.mac.limits = out.limits;
  return out;
}

bool TunePoint::feasible() const {
  if (!valid) return false;
  for (double g : constraints) {
    if (!(g <= 0.0)) return false;
  }
  return true;
}

int TunePoint::violated() const {
  int n = valid ? 0 : 1;
  for (double g : constraints) n += std::isnan(g) || g > 0.0 ? 1 : 0;
  return n;
}

double TunePoint::violation() const {
  double v = valid ? 0.0 : 1.0;
  for (double g : constraints) v += std::isnan(g) ? 1.0 : std::max(0.0, g);
  return v;
}

TuneResult Tune(const ControllerSpec& start, TuneEvaluator* evaluator, const TuneOptions& options,
                const std::atomic<bool>* stop) {
  if (start.type == "none") throw InputError("nothing to tune in the 'none' controller");
  AlgorithmByName(options.global_algorithm);  // fail on a bad name before any work
  if (!options.local_algorithm.empty()) AlgorithmByName(options.local_algorithm);
  TuneResult result;
  Search search(start, evaluator, options, stop, &result);
  search.EvaluateStart();
  const int global_evals =
      options.local_algorithm.empty()
          ? options.max_evaluations
          : static_cast<int>(std::lround(options.global_share * options.max_evaluations));
  bool go_on =
      RunStage(&search, options.global_algorithm, global_evals, search.StartUnit(), options.seed);
  if (go_on && !options.local_algorithm.empty()) {
    RunStage(&search, options.local_algorithm, options.max_evaluations - global_evals,
             search.BestUnit(), options.seed + 1);
  }
  search.Finish();
  if (search.stop_reason().empty()) {
    result.stop_reason =
        result.evaluations >= options.max_evaluations ? "max evaluations" : "converged";
  }
  if (!result.best_feasible) result.stop_reason += evaluator->InfeasibleSuffix();
  result.provenance = search.Provenance();
  result.best.provenance = result.provenance;
  search.WriteCheckpoint();
  return result;
}

TuneResult Tune(const ControllerSpec& start, const CostFunction& cost, const TuneOptions& options,
                const std::atomic<bool>* stop) {
  CostEvaluator evaluator(cost, options);
  return Tune(start, &evaluator, options, stop);
}

}  // namespace yawlab
