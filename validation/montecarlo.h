// `yawlab montecarlo`: a controller on every scenario of each of N samples of an uncertainty file's
// distributions (tuning/distributions.h); failure probabilities with exact intervals, metric
// percentiles, every sample, the worst samples as scenario files, plots (docs/montecarlo.md).
//
// Sample i draws from a stream that depends on (seed, i) only; the samples are spread over
// threads and MPI ranks (tuning/parallel_map.h) in batches, and everything written is computed
// from the samples in index order on the root rank, so the files are the same bytes for any
// --jobs and any rank count.
//
// Outputs under the output folder, each written atomically, montecarlo.json last:
//   montecarlo.json      per scenario: runs by status, failure probabilities with 95 %
//                        Clopper-Pearson intervals, percentiles 5/50/95 and the maximum of every
//                        metric, the worst samples (MonteCarloJson below)
//   samples.csv          one row per sample and scenario: the sampled values, the sensor seed,
//                        the status and every metric (numbers exact: %.17g)
//   worst/SCENARIO_topK_sampleI.json   the K-th worst sample of a scenario by peak |beta|: a
//                        scenario file `yawlab simulate --scenario FILE --controller C` reproduces
//   plots/               histograms of three metrics and peak |beta| against every sampled value,
//                        per scenario, with the CSV each is drawn from (not with plots = false)
#pragma once

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/metrics.h"
#include "sim/scenario.h"
#include "tuning/byte_codec.h"
#include "tuning/uncertainty.h"

namespace yawlab {

// A run's outcome: a RunStatus, or why the sample could not be run.
enum class SampleStatus : std::uint8_t {
  kCompleted,
  kStopped,
  kDiverged,  // a numerical fault: NaN or Inf in the state (sim/simulator.h)
  kSpun,
  kInvalid,  // the sampled scenario is impossible (e.g. sprung mass above the total)
  kError,    // an exception inside the run
};
const char* SampleStatusName(SampleStatus status);
// completed, stopped and spun runs are scored (their metrics count); the others are faults.
bool IsScored(SampleStatus status);

struct SampleRun {
  SampleStatus status = SampleStatus::kCompleted;
  std::string message;
  Metrics metrics;
};

struct MonteCarloSample {
  bool ran = false;  // false: not reached before an interruption
  DrawnSample drawn;
  std::vector<SampleRun> runs;  // one per scenario, in order
};

struct MonteCarloOptions {
  ControllerSpec controller;
  std::string controller_file;  // as given (for montecarlo.json and the worst files' text)
  std::vector<Scenario> scenarios;
  UncertaintySet uncertainty;  // its distributions
  std::uint64_t samples = 100;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out_dir = "results/montecarlo";
  bool plots = true;
  bool progress = true;                          // stderr, root rank only
  const std::atomic<bool>* interrupt = nullptr;  // set: finish the samples running, write
  int worst_per_scenario = 5;
};

struct MonteCarloResult {
  std::vector<MonteCarloSample> samples;  // every index (root rank; empty on the others); `ran`
                                          // says which were run
  std::uint64_t finished = 0;
  bool interrupted = false;
  bool any_fault = false;             // a diverged, invalid or error run
  std::vector<std::string> files;     // written (root rank only), montecarlo.json last
  std::vector<std::string> warnings;  // plots that could not be drawn
  nlohmann::ordered_json summary;     // montecarlo.json's content
};

// Runs sample `index`: draws it and runs every scenario (no trace).
MonteCarloSample RunSample(const MonteCarloOptions& options, std::uint64_t index);

// Runs every sample and (on the root rank) writes the outputs. Throws InputError when the
// uncertainty set has no distributions, std::runtime_error for an unwritable folder.
MonteCarloResult RunMonteCarlo(const MonteCarloOptions& options);

// montecarlo.json's content from the finished samples (monte_carlo_output.cc):
//   format "yawlab montecarlo 1", controller, uncertainty, seed, samples_requested,
//   samples_finished, interrupted, criteria (what counts as each failure), percentile_definition,
//   distributions [{name, keys, type, parameters}], scenarios [{scenario, file, runs,
//   status_counts, scored_runs, faults, failures {spin, beta_bound_violation, wheel_lock: {count,
//   probability, ci95_low, ci95_high}}, metrics {NAME: {finite, p5, p50, p95, max}}, worst
//   [{rank, sample, peak_abs_beta_rad, file}]}]. No NaN: a figure that does not exist is null.
nlohmann::ordered_json MonteCarloJson(const MonteCarloOptions& options,
                                      const MonteCarloResult& result);
// samples.csv's content.
std::string SamplesCsv(const MonteCarloOptions& options, const MonteCarloResult& result);
// Writes worst/, plots/, samples.csv and montecarlo.json; fills result->files and warnings.
void WriteMonteCarloOutputs(const MonteCarloOptions& options, MonteCarloResult* result);
// The indices of the samples of scenario `s` with the largest peak |beta| among its scored runs,
// largest first (ties: the lower index first), at most `count`.
std::vector<std::uint64_t> WorstSamples(const MonteCarloResult& result, size_t s, size_t count);
// The scenario of sample `index` on scenario `s`, named SCENARIO_sampleINDEX, as worst/ holds it.
Scenario SampleScenario(const MonteCarloOptions& options, size_t s, const MonteCarloSample& sample,
                        std::uint64_t index);

// The scenarios' names, made unique (a second "x" is "x_2"): their labels in every output.
std::vector<std::string> ScenarioLabels(const MonteCarloOptions& options);

// Byte encodings for the ranks (tuning/byte_codec.h).
template <class Io, class R, IfType<SampleRun, R> = 0>
void Fields(Io& io, R& r) {
  io(r.status);
  io(r.message);
  io(r.metrics);
}
template <class Io, class S, IfType<MonteCarloSample, S> = 0>
void Fields(Io& io, S& s) {
  io(s.ran);
  io(s.drawn.values);
  io(s.drawn.sensor_seed);
  io(s.runs);
}

}  // namespace yawlab
