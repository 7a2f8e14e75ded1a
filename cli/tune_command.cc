#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "model/io/atomic_file.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "tuning/design_spec.h"
#include "tuning/parallel_map.h"
#include "tuning/standards_evaluation.h"
#include "tuning/tune.h"
#include "tuning/verify.h"

namespace yawlab::cli {

namespace {
// `yawlab tune --spec`: the design problem of a spec file.
int TuneSpec(const Args& args, TuneOptions options, int jobs, const std::string& data) {
  for (const char* other : {"scenarios", "uncertainty", "weights"}) {
    if (args.Has(other)) {
      throw UsageError(std::string("--") + other + " cannot be combined with --spec (the spec " +
                       "names its evaluation set and weights)");
    }
  }
  if (args.Flag("require-verified")) {
    throw UsageError("--require-verified cannot be combined with --spec");
  }
  DesignSpec spec = LoadDesignSpec(args.Get("spec", ""), data);
  if (args.Has("vehicle")) {
    const std::string file = args.Get("vehicle", "");
    UseVehicle(&spec, LoadVehicle(file), file);
  }
  const ControllerSpec start = LoadControllerSpec(args.Get("controller", spec.start_controller));
  if (!args.Has("algorithm")) {
    options.global_algorithm = spec.search.global_algorithm;
    options.local_algorithm = spec.search.local_algorithm;
  }
  if (!args.Has("max-evals")) options.max_evaluations = spec.search.max_evaluations;
  if (!args.Has("seed")) options.seed = spec.search.seed;
  if (!args.Has("time-budget-s")) options.time_budget_s = spec.search.time_budget_s;
  options.global_share = spec.search.global_share;
  options.variables = spec.variables;
  StandardsEvaluator evaluator(spec, jobs);
  if (Ranks::root()) PrepareOutputFile(options.out_file);  // fail now, not at the first improvement
  std::cerr << "tune: design spec " << spec.file << " (" << evaluator.RequirementCount()
            << " requirements), " << jobs
            << " thread(s); Ctrl-C stops and keeps the best so far in " << options.out_file << "\n";
  const TuneResult r = [&] {
    const InterruptScope interrupt;
    return Tune(start, &evaluator, options, &InterruptScope::flag());
  }();

  std::cout << fmt::format("tune: {} after {} evaluations ({} full checks), {:.1f} s\n",
                           r.stop_reason, r.evaluations, evaluator.verifications(), r.wall_time_s);
  std::cout << "cost before " << r.start_cost.total << "  after " << r.best_cost.total << "\n";
  bool all_met = r.best_report.value("all_requirements_met", false);
  const auto print = [&](const char* title, const nlohmann::json& report) {
    std::cout << title << "\n";
    int failed = 0;
    for (const nlohmann::json& q : report.value("requirements", nlohmann::json::array())) {
      const auto num = [&](const char* key) {
        return q[key].is_null() ? std::string("-") : fmt::format("{:.4g}", q[key].get<double>());
      };
      const bool met = q["met"].get<bool>();
      failed += met ? 0 : 1;
      std::cout << "  " << (met ? "met   " : "FAILED") << " " << q["name"].get<std::string>()
                << ": value " << num("value") << ", limit " << num("limit") << ", margin "
                << num("margin") << " " << q["unit"].get<std::string>() << "  ("
                << q["detail"].get<std::string>() << ")\n";
    }
    return failed;
  };
  print("requirements at the start:", r.start_report);
  const int failed = print("requirements at the best point (full evaluation):", r.best_report);
  if (failed > 0) {
    std::cout << failed << " requirement(s) not met: the best point does not satisfy the spec\n";
    all_met = false;
  } else {
    std::cout << "every requirement met\n";
  }
  std::cout << "wrote " << options.out_file << "\n";
  for (const std::string& e : r.errors)
    std::cerr << "tune: error inside the objective: " << e << "\n";
  for (const std::string& w : r.warnings) std::cerr << "tune: warning: " << w << "\n";
  return (r.errors.empty() && r.best_feasible && all_met &&
          r.stop_reason.rfind("interrupted", 0) != 0)
             ? 0
             : 1;
}

}  // namespace

const VerbSpec kTuneSpec = {
    "tune",
    {"--out FILE [--controller FILE] [--scenarios FILE,...] [--uncertainty FILE|none] "
     "[--weights TERM=W,...] [--require-verified] [--vehicle FILE] [--algorithm GLOBAL[+LOCAL]] "
     "[--max-evals N] [--time-budget-s S] [--seed N] [--jobs N] [--quiet]",
     "--spec FILE.json --out FILE [--controller FILE] [--vehicle FILE] "
     "[--algorithm GLOBAL[+LOCAL]] [--max-evals N] [--time-budget-s S] [--seed N] [--jobs N] "
     "[--quiet]"},
    "Searches the controller's gains (NLopt) against the scenario set on every corner of the "
    "uncertainty set and writes the tuned controller file (same format, with a provenance "
    "block). The file is rewritten atomically at every improvement: Ctrl-C or the time budget "
    "leave the best point so far.\n"
    "With --spec, a requirement-driven design problem (data/tune/standards.json, format in "
    "docs/file-formats.md, docs/tuning-to-standards.md): its variables, scenarios, uncertainty, "
    "standard tests (FMVSS 126, ISO 3888, ISO 7401), weights, requirements and search settings; "
    "--controller replaces its start controller, and --algorithm, --max-evals, --seed and "
    "--time-budget-s its search settings. Prints each requirement (value, limit, margin) of the "
    "best point, always checked on the full evaluation set.",
    {{"out", "FILE", "the tuned controller file (required)"},
     {"spec", "FILE.json", "the design problem (replaces --scenarios, --uncertainty, --weights)"},
     {"controller", "FILE",
      "the start controller (default: DATA/controllers/msmc_paper_tuned.json; with --spec, the "
      "spec's)"},
     {"scenarios", "FILE,...",
      "scenario files (default: DATA/scenarios/{dlc_gravel,jturn_slippery,jturn_ice_entry}.json)"},
     {"uncertainty", "FILE|none", "corners (default: DATA/uncertainty/paper_corners.json)"},
     {"weights", "TERM=W,...",
      "cost weights (default: yaw_rate_rms=1, sideslip_violation=1, brake_effort=0.05, "
      "afs_effort=0.05, chattering=0.05, speed_loss=0.05; each term normalised)"},
     {"require-verified", "",
      "add the sliding-condition bounds K >= K_min of `yawlab verify` (sampled states, no "
      "trajectories) as constraints"},
     {"vehicle", "FILE",
      "replace the nominal vehicle of every scenario and standard test (plant factors still "
      "apply)"},
     {"algorithm", "GLOBAL[+LOCAL]", "NLopt algorithms (default: GN_ISRES+LN_BOBYQA)"},
     {"max-evals", "N", "evaluations (default 1000)"},
     {"time-budget-s", "S", "stop after S seconds with the best point so far"},
     {"seed", "N", "seed of the global search (default 1)"},
     {"jobs", "N", "threads, in [1, 256] (default: the hardware threads)"},
     {"quiet", "", "no progress on stderr"}},
    "Exit code: 0 finished with a feasible point (with --spec: every requirement met), 1 "
    "interrupted, infeasible (a requirement not met) or an error inside the objective (the best "
    "point so far is still written), 2 bad usage or input.",
    {}};

int Tune(const std::vector<std::string>& argv) {
  const Args args(argv, kTuneSpec);
  if (args.help()) {
    std::cout << kTuneSpec.Help();
    return 0;
  }
  if (!args.Has("out")) throw UsageError("--out FILE is required (the tuned controller file)");
  const std::string data = DataDir();

  const auto integer = [&](const std::string& name, long long fallback, long long lo,
                           long long hi) { return args.Integer(name, fallback, lo, hi); };
  TuneOptions options;
  const std::string algorithm = args.Get("algorithm", "GN_ISRES+LN_BOBYQA");
  const size_t plus = algorithm.find('+');
  options.global_algorithm = algorithm.substr(0, plus);
  options.local_algorithm = plus == std::string::npos ? "" : algorithm.substr(plus + 1);
  options.max_evaluations = static_cast<int>(integer("max-evals", 1000, 1, 10000000));
  options.seed = static_cast<unsigned>(integer("seed", 1, 0, 4294967295L));
  const long cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = static_cast<int>(integer("jobs", cores, 1, 256));
  if (args.Has("time-budget-s")) {
    const std::string v = args.Get("time-budget-s", "");
    char* end = nullptr;
    options.time_budget_s = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(options.time_budget_s > 0)) {
      throw UsageError("--time-budget-s expects a positive number of seconds, got '" + v + "'");
    }
  }
  options.out_file = args.Get("out", "");
  options.progress = !args.Flag("quiet");
  // The command in the provenance leaves out what cannot change the result (the thread count,
  // progress output), so that the same tune gives the same bytes however it was run.
  options.command_line = "yawlab tune";
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--jobs") {
      ++i;
    } else if (argv[i] != "--quiet") {
      options.command_line += " " + argv[i];
    }
  }

  if (args.Has("spec")) return TuneSpec(args, options, jobs, data);

  const ControllerSpec start =
      LoadControllerSpec(args.Get("controller", data + "/controllers/msmc_paper_tuned.json"));
  std::vector<Scenario> scenarios;
  for (const std::string& f :
       SplitList(args.Get("scenarios", data + "/scenarios/dlc_gravel.json," + data +
                                           "/scenarios/jturn_slippery.json," + data +
                                           "/scenarios/jturn_ice_entry.json"))) {
    scenarios.push_back(LoadScenario(f));
  }
  if (args.Has("vehicle")) {
    const std::string file = args.Get("vehicle", "");
    const VehicleParamsd vehicle = LoadVehicle(file);
    for (Scenario& s : scenarios) s = WithVehicle(s, vehicle, file);
  }
  const std::string uncertainty_file =
      args.Get("uncertainty", data + "/uncertainty/paper_corners.json");
  const UncertaintySet uncertainty =
      uncertainty_file == "none" ? NominalOnly() : LoadUncertaintySet(uncertainty_file);
  if (args.Flag("require-verified")) {
    VerifyOptions verify;
    verify.trajectories = false;  // K_min from sampled states: independent of the gains, cheap
    // Computed once: without trajectories the bounds do not depend on the gains.
    const auto bounds = GainBoundsFunction(scenarios, uncertainty, verify)(start);
    for (const auto& [path, k_min] : bounds) {
      std::cerr << "tune: constraint " << path << " >= " << k_min << " (yawlab verify)\n";
    }
    options.gain_bounds = [bounds](const ControllerSpec&) { return bounds; };
  }
  CostWeights weights;
  for (const std::string& item : SplitList(args.Get("weights", ""))) {
    const size_t eq = item.find('=');
    const std::string term = item.substr(0, eq);
    double* w = term == "yaw_rate_rms"         ? &weights.yaw_rate_rms
                : term == "sideslip_violation" ? &weights.sideslip_violation
                : term == "brake_effort"       ? &weights.brake_effort
                : term == "afs_effort"         ? &weights.afs_effort
                : term == "chattering"         ? &weights.chattering
                : term == "speed_loss"         ? &weights.speed_loss
                                               : nullptr;
    char* end = nullptr;
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    const double v = std::strtod(value.c_str(), &end);
    if (w == nullptr || value.empty() || *end != '\0' || !(v >= 0.0) || !std::isfinite(v)) {
      throw UsageError(
          "--weights expects TERM=W with W >= 0 and TERM one of yaw_rate_rms, "
          "sideslip_violation, brake_effort, afs_effort, chattering, speed_loss; "
          "got '" +
          item + "'");
    }
    *w = v;
  }
  const CostFunction cost(scenarios, uncertainty, weights, jobs);
  if (Ranks::root()) PrepareOutputFile(options.out_file);  // fail now, not at the first improvement
  std::cerr << "tune: " << cost.runs_per_evaluation() << " runs per evaluation on " << jobs
            << " thread(s); Ctrl-C stops and keeps the best so far in " << options.out_file << "\n";
  const TuneResult r = [&] {
    const InterruptScope interrupt;
    return Tune(start, cost, options, &InterruptScope::flag());
  }();

  std::cout << fmt::format("tune: {} after {} evaluations, {:.1f} s\n", r.stop_reason,
                           r.evaluations, r.wall_time_s);
  std::cout << "cost before " << r.start_cost.total << "  after " << r.best_cost.total
            << (r.best_feasible ? "" : "  (INFEASIBLE: a constraint is violated)") << "\n";
  r.start_cost.VisitTerms([&](const char* name, double before) {
    double after = 0;
    r.best_cost.VisitTerms([&](const char* n2, double v) {
      if (std::string(n2) == name) after = v;
    });
    std::cout << "  " << name << ": " << before << " -> " << after << "\n";
  });
  std::cout << "  max peak |beta| " << r.start_cost.max_peak_beta_rad << " -> "
            << r.best_cost.max_peak_beta_rad << " rad, spun runs " << r.start_cost.spun_runs
            << " -> " << r.best_cost.spun_runs << " of " << r.best_cost.runs << "\n";
  std::cout << "wrote " << options.out_file << "\n";
  for (const std::string& e : r.errors)
    std::cerr << "tune: error inside the objective: " << e << "\n";
  for (const std::string& w : r.warnings) std::cerr << "tune: warning: " << w << "\n";
  return (r.errors.empty() && r.best_feasible && r.stop_reason != "interrupted") ? 0 : 1;
}

}  // namespace yawlab::cli
