// `yawlab montecarlo`: failure probabilities of a controller over sampled plants, roads and
// sensors (validation/montecarlo.h, docs/montecarlo.md).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "model/io/atomic_file.h"
#include "sim/io/scenario_io.h"
#include "tuning/parallel_map.h"
#include "validation/montecarlo.h"

namespace yawlab::cli {

const VerbSpec kMonteCarloSpec = {
    "montecarlo",
    {"[--controller none|FILE] [--scenarios FILE,...] [--uncertainty FILE] [--samples N] "
     "[--seed N] [--jobs N] [--out DIR] [--no-plots] [--quiet]"},
    "Runs the controller on every scenario for each of N samples of the uncertainty file's "
    "distributions (tuning/distributions.h) and writes DIR/montecarlo.json (per scenario: spin, "
    "sideslip-bound and wheel-lock probabilities with 95 % Clopper-Pearson intervals, metric "
    "percentiles 5/50/95 and maximum), DIR/samples.csv (every sample's values and metrics), "
    "DIR/worst/ (the 5 samples with the largest peak |beta| per scenario, as scenario files that "
    "`yawlab simulate --scenario FILE --controller C` reproduces) and DIR/plots/ (histograms, "
    "peak |beta| against every sampled value).",
    Joined(
        {{"controller", "none|FILE",
          "the controller (default: DATA/controllers/msmc_default.json)"},
         {"scenarios", "FILE,...", "scenario files (default: DATA/scenarios/jturn_slippery.json)"},
         {"uncertainty", "FILE",
          "the distributions (default: DATA/uncertainty/paper_montecarlo.json)"},
         {"samples", "N", "samples, in [1, 1e8] (default 1000)"},
         {"seed", "N", "seed (default 1)"},
         {"jobs", "N", "threads, in [1, 256] (default: the hardware threads)"},
         {"out", "DIR", "output folder (default: results/montecarlo)"}},
        Joined(PlotOptions(/*default_on=*/true), {{"quiet", "", "no progress and ETA on stderr"}})),
    "Sample i depends on (seed, i) only: the files are the same bytes for any --jobs and any "
    "number of MPI ranks (mpirun -np R yawlab montecarlo ...: docs/montecarlo.md). Ctrl-C stops "
    "after the samples running and writes the finished ones, marked \"interrupted\": true.\n"
    "Exit code: 0 written, 1 interrupted or a run diverged, was impossible or failed (counted in "
    "montecarlo.json), 2 bad usage or input.",
    {}};

int MonteCarlo(const std::vector<std::string>& argv) {
  const Args args(argv, kMonteCarloSpec);
  if (args.help()) {
    std::cout << kMonteCarloSpec.Help();
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string data = DataDir();
  MonteCarloOptions options;
  options.samples = static_cast<std::uint64_t>(args.Integer("samples", 1000, 1, 100000000));
  options.seed = static_cast<std::uint64_t>(args.Integer("seed", 1, 0, 9223372036854775807LL));
  const long long cores = std::max(1u, std::thread::hardware_concurrency());
  options.jobs = static_cast<int>(args.Integer("jobs", cores, 1, 256));
  options.out_dir = args.Get("out", "results/montecarlo");
  while (options.out_dir.size() > 1 && options.out_dir.back() == '/') options.out_dir.pop_back();
  options.plots = args.Plots(/*fallback=*/true);
  options.progress = !args.Flag("quiet");
  options.controller_file = args.Get("controller", data + "/controllers/msmc_default.json");
  options.controller = LoadControllerSpec(options.controller_file, ProvenanceRead::kCheckOnly);
  for (const std::string& f :
       SplitList(args.Get("scenarios", data + "/scenarios/jturn_slippery.json"))) {
    options.scenarios.push_back(LoadScenario(f));
  }
  if (options.scenarios.empty()) throw UsageError("--scenarios names no file");
  options.uncertainty = LoadUncertaintySet(
      args.Get("uncertainty", data + "/uncertainty/paper_montecarlo.json"), false);
  if (Ranks::root()) PrepareOutputFile(options.out_dir + "/montecarlo.json");

  if (options.progress && Ranks::root()) {
    fmt::print(stderr,
               "montecarlo: {} samples x {} scenario(s), {} thread(s) x {} rank(s); Ctrl-C "
               "stops and writes the finished samples\n",
               options.samples, options.scenarios.size(), options.jobs, Ranks::size());
  }
  const MonteCarloResult result = [&] {
    const InterruptScope interrupt;
    options.interrupt = &InterruptScope::flag();
    return RunMonteCarlo(options);
  }();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!Ranks::root()) return result.interrupted || result.any_fault ? 1 : 0;  // it wrote nothing
  for (const auto& s : result.summary["scenarios"]) {
    const auto& f = s["failures"];
    const auto line = [&](const char* name) {
      const auto& e = f[name];
      std::cout << fmt::format("  {:<22} {:6} of {:6}  p = {:.4f}  95 % CI [{:.4f}, {:.4f}]\n",
                               name, e["count"].get<unsigned long long>(),
                               s["scored_runs"].get<unsigned long long>(),
                               e["probability"].is_null() ? 0.0 : e["probability"].get<double>(),
                               e["ci95_low"].get<double>(), e["ci95_high"].get<double>());
    };
    const auto& beta = s["metrics"]["peak_abs_beta_rad"];
    std::cout << s["scenario"].get<std::string>() << ": " << s["runs"] << " runs, " << s["faults"]
              << " faults\n";
    line("spin");
    line("beta_bound_violation");
    line("wheel_lock");
    if (!beta["p50"].is_null()) {
      std::cout << fmt::format(
          "  peak |beta| rad: p5 {:.4f}  p50 {:.4f}  p95 {:.4f}  max {:.4f} (sample {})\n",
          beta["p5"].get<double>(), beta["p50"].get<double>(), beta["p95"].get<double>(),
          beta["max"].get<double>(),
          s["worst"].empty() ? 0ull : s["worst"][0]["sample"].get<unsigned long long>());
    }
  }
  for (const std::string& w : result.warnings) std::cerr << "yawlab: warning: " << w << "\n";
  std::cout << fmt::format("wrote {}/montecarlo.json ({} files){}; wall time {:.1f} s\n",
                           options.out_dir, result.files.size(),
                           result.interrupted ? ", INTERRUPTED" : "", wall_s);
  return result.interrupted || result.any_fault ? 1 : 0;
}

}  // namespace yawlab::cli
